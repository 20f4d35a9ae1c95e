/// \file
/// Python's InputError / ProblemFileError for the C++ exceptions, and OMPL's console (on stderr, level).

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>

#include <ompl/util/Console.h>
#include <ompl/util/Exception.h>

#include "bindings.h"
#include "cablenav/Errors.h"
#include "cablenav/problem/TextCheck.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace cablenav::python
{

    /// OMPL's messages in OMPL's format, all of them on stderr
    class StderrOutputHandler : public ompl::msg::OutputHandler
    {
    public:
        void log(const std::string &text, ompl::msg::LogLevel level, const char *filename, int line) override
        {
            static const char *const prefix[] = {"Debug:   ", "Info:    ", "Warning: ", "Error:   "};
            const int k = std::min(std::max(static_cast<int>(level), 0), 3);
            std::string s = std::string(prefix[k]) + text + "\n";
            if (level >= ompl::msg::LOG_WARN)
                s += "         at line " + std::to_string(line) + " in " + (filename ? filename : "?") + "\n";
            std::fputs(s.c_str(), stderr);
            std::fflush(stderr);
        }
    };

    void bind_errors(nb::module_ &m)
    {
        // Translators are tried newest first: ProblemFileError (which also carries .file and .key) before
        // InputError, before nanobind's defaults (std::invalid_argument -> ValueError, ...).
        nb::exception<InputError> inputError(m, "InputError", PyExc_ValueError);
        static PyObject *inputErrorType = inputError.ptr();
        inputError.doc() = "Bad input (a model, a file, a key or a value of the wrong form); a ValueError.";
        nb::exception<ProblemFileError> fileError(m, "ProblemFileError", inputError);
        fileError.doc() = "An error in a problem file; the message starts with \"FILE: KEY: \". Raised errors carry "
                          "the attributes .file and .key (empty when the error is about the whole file).";
        nb::register_exception_translator(
            [](const std::exception_ptr &p, void *payload) {
                try
                {
                    std::rethrow_exception(p);
                }
                catch (const ProblemFileError &e)
                {
                    const nb::handle type(static_cast<PyObject *>(payload));
                    try
                    {
                        nb::object exc = type(problem::printableText(e.what()));
                        exc.attr("file") = e.file();
                        exc.attr("key") = e.key();
                        PyErr_SetObject(type.ptr(), exc.ptr());
                    }
                    catch (nb::python_error &pe)
                    {
                        pe.restore();
                    }
                }
                catch (const InputError &e)  // valid one-line UTF-8 whatever bytes a file quoted
                {
                    PyErr_SetString(inputErrorType, problem::printableText(e.what()).c_str());
                }
            },
            fileError.ptr());
        // OMPL's own exceptions (e.g. a planner parameter value it rejects) are bad input too
        nb::register_exception_translator(
            [](const std::exception_ptr &p, void *payload) {
                try
                {
                    std::rethrow_exception(p);
                }
                catch (const ompl::Exception &e)
                {
                    PyErr_SetString(static_cast<PyObject *>(payload),
                                    problem::printableText(std::string("OMPL: ") + e.what()).c_str());
                }
            },
            inputError.ptr());

        // OMPL's console: everything on stderr (OMPL's own handler prints DEBUG / INFO on stdout, which would mix
        // with the CLI's JSON there), WARN by default (INFO lines are progress chatter). The handler is never
        // freed: OMPL may log during static destruction.
        ompl::msg::useOutputHandler(new StderrOutputHandler());
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        m.def(
            "set_log_level",
            [](const std::string &level) {
                static const std::map<std::string, ompl::msg::LogLevel> levels = {{"debug", ompl::msg::LOG_DEBUG},
                                                                                  {"info", ompl::msg::LOG_INFO},
                                                                                  {"warn", ompl::msg::LOG_WARN},
                                                                                  {"error", ompl::msg::LOG_ERROR},
                                                                                  {"none", ompl::msg::LOG_NONE}};
                const auto it = levels.find(level);
                if (it == levels.end())
                    throw InputError("log level: expected debug, info, warn, error or none, got " + quote(level));
                ompl::msg::setLogLevel(it->second);
            },
            "level"_a,
            "Set the level of OMPL's console messages (C++ OMPL 1.5.2, on stderr): \"debug\", \"info\", \"warn\" "
            "(the default), \"error\" or \"none\".");
        m.def(
            "get_log_level",
            [] {
                switch (ompl::msg::getLogLevel())
                {
                    case ompl::msg::LOG_DEV2:
                    case ompl::msg::LOG_DEV1:
                    case ompl::msg::LOG_DEBUG:
                        return std::string("debug");
                    case ompl::msg::LOG_INFO:
                        return std::string("info");
                    case ompl::msg::LOG_WARN:
                        return std::string("warn");
                    case ompl::msg::LOG_ERROR:
                        return std::string("error");
                    default:
                        return std::string("none");
                }
            },
            "The level of OMPL's console messages.");
    }
}  // namespace cablenav::python
