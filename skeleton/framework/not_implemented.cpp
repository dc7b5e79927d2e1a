#include "not_implemented.h"

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>

namespace caustic {

namespace {

std::mutex reportedMutex;
std::set<std::string>& reportedTasks()
{
    static std::set<std::string> tasks;  // function-local: safe to use from static initialisers
    return tasks;
}

// Written only before main() (by the stubs' registrations), read after.
std::set<std::string>& registeredStubs()
{
    static std::set<std::string> tasks;
    return tasks;
}

// Stubs are reached once per camera sample, from every render thread. Each thread
// remembers the tasks it has already passed on, so the shared mutex is taken at most once
// per task and thread instead of millions of times.
bool seenByThisThread(const char* taskId)
{
    thread_local std::vector<const char*> seen;
    for (const char* id : seen)
        if (id == taskId || std::strcmp(id, taskId) == 0) return true;
    seen.push_back(taskId);
    return false;
}

}  // namespace

bool detail::registerStub(const char* taskId)
{
    registeredStubs().insert(taskId);
    return true;
}

void(reportNotImplemented)(const char* taskId, const char* file, int line)
{
    if (seenByThisThread(taskId)) return;
    std::lock_guard lock(reportedMutex);
    if (!reportedTasks().insert(taskId).second) return;
    // One fputs of a finished line, so messages from different threads never interleave.
    // On a terminal, the line first clears the progress bar, which redraws itself below.
    char message[1024];
    std::snprintf(message, sizeof message,
                  "%scaustic: TODO(%s) is not implemented yet (%s:%d); the render goes on with a "
                  "neutral value (black) there. See handouts/assignment.md, section %s.\n",
                  isatty(fileno(stderr)) ? "\r\033[K" : "", taskId, file, line, taskId);
    std::fputs(message, stderr);
}

std::vector<std::string> notImplementedTasks()
{
    std::lock_guard lock(reportedMutex);
    return {reportedTasks().begin(), reportedTasks().end()};
}

std::vector<std::string> stubbedTasks()
{
    return {registeredStubs().begin(), registeredStubs().end()};
}

std::string notImplementedSummary()
{
    const std::vector<std::string> reached = notImplementedTasks();
    if (reached.empty()) return {};
    std::string summary = "not implemented:", unreached;
    for (const std::string& task : reached) summary += " " + task;
    for (const std::string& task : stubbedTasks())
        if (!std::binary_search(reached.begin(), reached.end(), task)) unreached += " " + task;
    if (!unreached.empty()) summary += "; also still stubs, though this run did not reach them:" + unreached;
    return summary + " (see handouts/assignment.md)";
}

}  // namespace caustic
