#pragma once
// Two tiers of errors (see README "Errors"):
//  - InputError: bad input from a user (a file, a case, a parameter). Carries where it happened
//    (file, line, loop, cell...) so the message reads "file:line: what is wrong".
//  - internal invariants are checked with assert() in debug builds.
#include <stdexcept>
#include <string>

namespace hymesh {

class InputError : public std::runtime_error {
public:
  // `where` names the place: "mesh.su2:17", "case.toml: body 'main' loop 0 point 12", ...
  InputError(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const { return where_; }

private:
  std::string where_;
};

// "file:line" for messages; line 0 means the file as a whole.
std::string file_line(const std::string& file, long line);

}  // namespace hymesh
