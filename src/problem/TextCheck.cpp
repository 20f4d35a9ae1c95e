#include "cablenav/problem/TextCheck.h"

namespace cablenav::problem
{
    namespace
    {
        /// length of the valid UTF-8 sequence at s[i], 0 if none
        std::size_t sequenceLength(const std::string &s, std::size_t i)
        {
            const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
            const unsigned char c = b(i);
            if (c < 0x80)
                return 1;
            std::size_t n = 0;
            unsigned int cp = 0;
            if (c >= 0xc2 && c <= 0xdf)
                n = 2, cp = c & 0x1f;
            else if (c >= 0xe0 && c <= 0xef)
                n = 3, cp = c & 0x0f;
            else if (c >= 0xf0 && c <= 0xf4)
                n = 4, cp = c & 0x07;
            else
                return 0;
            if (i + n > s.size())
                return 0;
            for (std::size_t k = 1; k < n; ++k)
            {
                if ((b(i + k) & 0xc0) != 0x80)
                    return 0;
                cp = (cp << 6) | (b(i + k) & 0x3f);
            }
            if ((n == 3 && (cp < 0x800 || (cp >= 0xd800 && cp <= 0xdfff))) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)))
                return 0;
            return n;
        }
    }  // namespace

    bool isValidUtf8(const std::string &s)
    {
        for (std::size_t i = 0; i < s.size();)
        {
            const std::size_t n = sequenceLength(s, i);
            if (n == 0)
                return false;
            i += n;
        }
        return true;
    }

    std::string printableText(const std::string &s)
    {
        static const char *hex = "0123456789abcdef";
        std::string out;
        out.reserve(s.size());
        for (std::size_t i = 0; i < s.size();)
        {
            const std::size_t n = sequenceLength(s, i);
            const auto c = static_cast<unsigned char>(s[i]);
            if (n == 0 || (n == 1 && (c < 0x20 || c == 0x7f)))
            {
                out += "\\x";
                out += hex[c >> 4];
                out += hex[c & 15];
                ++i;
                continue;
            }
            out.append(s, i, n);
            i += n;
        }
        return out;
    }
}  // namespace cablenav::problem
