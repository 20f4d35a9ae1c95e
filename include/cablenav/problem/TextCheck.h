#pragma once

#include <string>

namespace cablenav::problem
{
    /// \brief Whether \p s is valid UTF-8 (no overlong forms, no surrogates, at most U+10FFFF).
    bool isValidUtf8(const std::string &s);

    /// \brief \p s as valid one-line UTF-8 for messages: invalid bytes and control characters (CR, NUL, ...)
    /// written as \\xHH.
    std::string printableText(const std::string &s);
}  // namespace cablenav::problem
