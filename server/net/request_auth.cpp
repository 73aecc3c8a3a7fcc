#include "net/request_auth.hpp"

#include "net/responses.hpp"

namespace litstream::net {

std::optional<std::string> bearer_token(const Request& req) {
  const auto it = req.find(http::field::authorization);
  if (it == req.end()) return std::nullopt;
  std::string_view v(it->value().data(), it->value().size());
  if (v.size() < 7 || !beast::iequals(bsv(v.substr(0, 7)), "Bearer ")) return std::nullopt;
  v.remove_prefix(7);
  while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
  while (!v.empty() && (v.back() == ' ' || v.back() == '\t')) v.remove_suffix(1);
  if (v.empty()) return std::nullopt;
  return std::string(v);
}

std::optional<Response> refusal(ServerState& state, const Request& req,
                                const ServerState::AccessCheck& check, const std::string& what) {
  using A = ServerState::Access;
  const ReplyTo to = reply_to(req);
  switch (check.access) {
    case A::Ok: return std::nullopt;
    case A::NoToken: {
      state.metrics().refuse(stream::Refusal::Unauthorized);
      Response res =
          json_error(to, http::status::unauthorized, what + " needs Authorization: Bearer <token>");
      res.set(http::field::www_authenticate, "Bearer realm=\"litstream\"");
      return res;
    }
    case A::WrongToken:
      state.metrics().refuse(stream::Refusal::Forbidden);
      return json_error(to, http::status::forbidden, "the token does not allow " + what);
    case A::Locked:
      state.metrics().refuse(stream::Refusal::Locked);
      return json_error(to, http::status::locked,
                        what + " is refused: the room is locked by the teacher");
    case A::Throttled: {
      const auto seconds = (check.retry_after.count() + 999) / 1000;
      Response res = json_error(to, http::status::too_many_requests,
                                "too many wrong tokens from your address: try again in " +
                                    std::to_string(seconds) + " s");
      res.set(http::field::retry_after, std::to_string(seconds));
      return res;
    }
  }
  return std::nullopt;
}

std::optional<Response> check_write(ServerState& state, const stream::Room& room,
                                    const Request& req, std::string_view client) {
  return refusal(state, req, state.write_access(room, bearer_token(req), client),
                 "changing room '" + room.name() + "'" +
                     (room.is_protected() ? " (it is protected)" : ""));
}

std::optional<Response> check_admin(ServerState& state, const Request& req, std::string_view client,
                                    const std::string& what) {
  if (!state.admin_mode()) return std::nullopt;
  return refusal(state, req, state.admin_access(bearer_token(req), client), what);
}

std::optional<Response> check_teacher(ServerState& state, const Request& req,
                                      std::string_view client, const std::string& what) {
  if (!state.admin_mode()) {
    state.metrics().refuse(stream::Refusal::Forbidden);
    return json_error(reply_to(req), http::status::forbidden,
                      what +
                          " needs admin mode: start the server with LITSTREAM_ADMIN_TOKEN "
                          "set (or --admin-token-file)");
  }
  return refusal(state, req, state.admin_access(bearer_token(req), client), what);
}

}  // namespace litstream::net
