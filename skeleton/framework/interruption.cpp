#include "interruption.h"

#include <unistd.h>
#include <csignal>
#include <cstring>

namespace caustic {

namespace {

// Only lock-free atomics and fixed buffers: a signal handler may touch nothing else.
std::atomic<bool> stopRequested{false};
std::atomic<int> firstSignal{0};
std::atomic<bool> temporaryFileSet{false};
char temporaryFile[4096];

static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

void writeMessage(const char* text)
{
    const ssize_t written = write(STDERR_FILENO, text, std::strlen(text));
    (void)written;  // nothing to be done about a closed stderr here
}

extern "C" void onInterrupt(int signal)
{
    int expected = 0;
    if (firstSignal.compare_exchange_strong(expected, signal)) {
        stopRequested.store(true);
        writeMessage(signal == SIGINT ? "\ncaustic: interrupted (SIGINT)" : "\ncaustic: interrupted (SIGTERM)");
        writeMessage(
            ": finishing the tiles in progress, then writing what is done "
            "(interrupt again to stop at once, without writing)\n");
        return;
    }
    if (temporaryFileSet.load()) unlink(temporaryFile);
    writeMessage("\ncaustic: stopped at once\n");
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

}  // namespace

void installInterruptHandlers()
{
    struct sigaction action {};
    action.sa_handler = onInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;  // file writes in progress carry on after the first signal
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

const std::atomic<bool>& interruptRequested()
{
    return stopRequested;
}

int interruptSignal()
{
    return firstSignal.load();
}

TemporaryFileGuard::TemporaryFileGuard(const std::filesystem::path& path)
{
    const std::string& text = path.native();
    if (text.size() >= sizeof temporaryFile) return;  // too long to remember: left behind, harmless
    temporaryFileSet.store(false);
    std::memcpy(temporaryFile, text.c_str(), text.size() + 1);
    temporaryFileSet.store(true);
}

TemporaryFileGuard::~TemporaryFileGuard()
{
    temporaryFileSet.store(false);
}

}  // namespace caustic
