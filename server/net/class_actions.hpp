// What the teacher's class actions share (net/class_api.cpp, net/class_shader.cpp): the JSON
// body of a request, the rooms it names ("rooms": "*" or a list) and one action done to each
// of them, with every room's result in the answer.
#pragma once

#include <functional>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "net/http_types.hpp"
#include "net/server_state.hpp"

namespace litstream::net {

// A refusal of the whole request; nothing has changed.
struct BadRequest {
  http::status status = http::status::bad_request;
  std::string message;
  std::string path;
};

// The JSON object of a POST body, with only the `allowed` fields (else throws BadRequest).
nlohmann::json object_body(const Request& req, std::initializer_list<std::string_view> allowed,
                           std::string_view shape);
// The rooms of doc's "rooms": "*" (every room of class `klass`, or of the server) or a list of
// names (throws BadRequest for any other value).
std::vector<std::string> target_rooms(ServerState& state, const nlohmann::json& doc,
                                      const std::string& klass);
// `act` done to each room of doc's "rooms" in the class: the answer has every room's result
// (`act`'s fields, or an error of its own) and how many took it; the log says `what`.
Response each_room(ServerState& state, const Request& req, const nlohmann::json& doc,
                   const std::string& klass, const std::string& what,
                   const std::function<nlohmann::json(stream::Room&)>& act);

}  // namespace litstream::net
