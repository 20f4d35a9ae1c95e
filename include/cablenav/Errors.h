#pragma once

#include <stdexcept>
#include <string>

namespace cablenav
{
    /// \brief Bad input from a user: a model, a file, a key or a value that does not have the expected form.
    /// The message names what was wrong and what was expected. Python sees it as cablenav.InputError
    /// (a ValueError subclass).
    class InputError : public std::invalid_argument
    {
    public:
        explicit InputError(const std::string &what) : std::invalid_argument(what)
        {
        }
    };

    /// \brief An error in a problem file: the message starts with "FILE: KEY: ".
    class ProblemFileError : public InputError
    {
    public:
        ProblemFileError(const std::string &file, const std::string &key, const std::string &what)
          : InputError(file + ": " + (key.empty() ? std::string() : key + ": ") + what), file_(file), key_(key)
        {
        }
        const std::string &file() const
        {
            return file_;
        }
        const std::string &key() const
        {
            return key_;
        }

    private:
        std::string file_;
        std::string key_;
    };
}  // namespace cablenav
