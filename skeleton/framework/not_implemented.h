// How the skeleton's stubs say "this task is not written yet".
//
// Every stub in the student files calls reportNotImplemented(task, __FILE__, __LINE__) and
// then returns a neutral value (black, zero, "no direction"), so the program keeps running
// and the image is black where work is missing. The first call for a task prints one line
// to stderr; later calls (from any thread) print nothing, so a render does not drown in
// messages. The trace program lists the tasks that were reached at the end of the run, and
// the grader uses the same list to tell "not implemented" from "implemented but wrong".
#pragma once

#include <string>
#include <vector>

namespace caustic {

// Records that the stub of `taskId` (e.g. "A1.2") was reached at file:line. Thread-safe;
// prints "caustic: TODO(A1.2) is not implemented yet (file:line) ..." once per task per run.
// `taskId` and `file` must be string literals (or otherwise outlive the program).
void reportNotImplemented(const char* taskId, const char* file, int line);

// The tasks reported so far, sorted, each once.
std::vector<std::string> notImplementedTasks();

// One line for the end of a run, e.g. "not implemented: A1.3 A1.5 (see handouts/assignment.md)";
// empty when every stub that was reached has been replaced.
std::string notImplementedSummary();

}  // namespace caustic
