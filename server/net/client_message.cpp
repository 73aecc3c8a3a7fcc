#include "net/client_message.hpp"

#include <nlohmann/json.hpp>

#include "params/param_json.hpp"
#include "stream/room.hpp"

namespace litstream::net {

std::optional<ClientMessageError> handle_client_text(const params::ParamTable& table,
                                                     stream::Room& room, std::string_view text,
                                                     ClientAuth* auth) {
  try {
    const nlohmann::json msg = params::parse_json_text(text);
    if (!msg.is_object()) throw params::ParamError("", "a message is a JSON object with a \"type\"");
    const auto type = msg.find("type");
    if (type == msg.end() || !type->is_string())
      throw params::ParamError("/type", "a message needs a string \"type\"");
    if (*type == "auth") {
      const auto token = msg.find("token");
      if (token == msg.end() || !token->is_string())
        throw params::ParamError("/token", "an auth message needs a string \"token\"");
      if (!auth) throw params::ParamError("/type", "auth is not available on this connection");
      auth->may_write = auth->check && auth->check(token->get_ref<const std::string&>());
      auth->reply = auth->may_write ? R"({"type":"auth","ok":true})" : R"({"type":"auth","ok":false})";
      return std::nullopt;
    }
    if (*type == "params") {
      if (room.is_protected() && !(auth && auth->may_write))
        throw params::ParamError(
            "", "room '" + room.name() +
                    "' is protected: send {\"type\":\"auth\",\"token\":\"...\"} with its "
                    "token first to change its parameters (watching needs none)");
      const auto patch = msg.find("patch");
      if (patch == msg.end())
        throw params::ParamError("/patch", "a params message needs a \"patch\" (JSON merge patch)");
      room.update([&](const params::Params& current) {
        return params::apply_merge_patch(table, current, *patch);
      });
      return std::nullopt;
    }
    throw params::ParamError("/type", "unknown message type '" + type->get<std::string>() +
                                          "'; known: \"params\", \"auth\"");
  } catch (const params::ParamError& e) {
    return ClientMessageError{e.what(), e.path()};
  } catch (const std::exception& e) {
    return ClientMessageError{e.what(), ""};
  }
}

}  // namespace litstream::net
