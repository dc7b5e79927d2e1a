// How the skeleton's stubs say "this task is not written yet".
//
// Every stub in the student files calls reportNotImplemented(task, __FILE__, __LINE__) and
// then returns a neutral value (black, zero, "no direction"), so the program keeps running
// and the image is black where work is missing. The first call for a task prints one line
// to stderr; later calls (from any thread) print nothing, so a render does not drown in
// messages. The trace program lists the tasks that were reached at the end of the run, and
// the grader uses the same list to tell "not implemented" from "implemented but wrong".
//
// A stub also counts when it is never reached: the call below, wherever it is compiled in,
// registers its task before main() starts (stubbedTasks), so the closing line can name
// every task whose stub is still in place, reached or not. Deleting the call is what
// marks a task as written.
#pragma once

#include <string>
#include <vector>

namespace caustic {

// Records that the stub of `taskId` (e.g. "A1.2") was reached at file:line. Thread-safe;
// prints "caustic: TODO(A1.2) is not implemented yet (file:line) ..." once per task per run.
// `taskId` and `file` must be string literals (or otherwise outlive the program).
void(reportNotImplemented)(const char* taskId, const char* file, int line);

// The tasks reported so far (reached), sorted, each once.
std::vector<std::string> notImplementedTasks();

// The tasks whose stubs are compiled into this program, reached or not, sorted, each once.
std::vector<std::string> stubbedTasks();

// One line for the end of a run, empty when this run reached no stub; otherwise, e.g.
// "not implemented: A2.1 A2.6; also still stubs, though this run did not reach them: A2.4
// A2.5 (see handouts/assignment.md)", naming every task whose stub is still in place.
std::string notImplementedSummary();

namespace detail {

bool registerStub(const char* taskId);

// Instantiated by every compiled-in call of reportNotImplemented (each call its own Tag),
// and initialised, registering the task, before main() whether or not the call ever runs.
template <typename Tag>
struct StubRegistration {
    static inline const bool registered = registerStub(Tag::taskId());
};

template <typename Tag>
void reportStub(const char* file, int line)
{
    if (StubRegistration<Tag>::registered) (reportNotImplemented)(Tag::taskId(), file, line);
}

}  // namespace detail
}  // namespace caustic

// The stubs' call, reportNotImplemented("A1.2", __FILE__, __LINE__);, goes through the
// registration above.
#define reportNotImplemented(task, file, line)              \
    do {                                                    \
        struct StubTag {                                    \
            static const char* taskId() { return task; }    \
        };                                                  \
        ::caustic::detail::reportStub<StubTag>(file, line); \
    } while (false)
