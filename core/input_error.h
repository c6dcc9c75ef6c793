#pragma once
// Bad content in an input file, typed (issue 27, part 3): the file, the line and the key it is
// about, so that the library never needs to know which command-line option named the file.
// Derives from std::invalid_argument, which the CLI maps to exit status 2.

#include <stdexcept>
#include <string>

namespace sssval {

class InputError : public std::invalid_argument {
  public:
    /// \param file the input's path as the user gave it
    /// \param line 1-based line, or 0 when the problem is the file as a whole
    /// \param key the header key or column at fault, or empty
    /// \param problem what is wrong, without the location
    InputError(std::string file, int line, std::string key, const std::string& problem)
        : std::invalid_argument(Compose(file, line, key, problem)),
          file_(std::move(file)),
          line_(line),
          key_(std::move(key)) {}

    const std::string& file() const { return file_; }
    int line() const { return line_; }
    const std::string& key() const { return key_; }

  private:
    // "FILE:LINE: key 'KEY': PROBLEM", the parts that are known.
    static std::string Compose(const std::string& file, int line, const std::string& key,
                               const std::string& problem) {
        std::string out = file;
        if (line > 0) out.append(":").append(std::to_string(line));
        out.append(": ");
        if (!key.empty()) out.append("key '").append(key).append("': ");
        return out.append(problem);
    }
    std::string file_;
    int line_;
    std::string key_;
};

}  // namespace sssval
