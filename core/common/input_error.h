#pragma once
// The one error type for input the program cannot use: a file, a field in it, an argument or an
// array handed in from Python. Its message always names where, what and why, e.g.
//   "take1.clip.json: dir_vecs[12][3]: not a finite number"
// The CLI prints it and exits 2; the Python module raises it as ValueError.
#include <stdexcept>
#include <string>

namespace gesturegen {

class InputError : public std::runtime_error {
 public:
  // source: the file path or argument name; field: the field, tier or index inside it (may be
  // empty when the whole source is at fault); problem: what is wrong, in the user's words.
  InputError(std::string source, std::string field, std::string problem)
      : std::runtime_error(compose(source, field, problem)),
        source_(std::move(source)), field_(std::move(field)), problem_(std::move(problem)) {}

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& source, const std::string& field,
                             const std::string& problem) {
    std::string message = source;
    if (!field.empty()) message += ": " + field;
    message += ": " + problem;
    return message;
  }
  std::string source_, field_, problem_;
};

}  // namespace gesturegen
