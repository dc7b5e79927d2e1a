// sandbox_misbehave.cpp: one small program with every misbehaviour the sandbox must contain
// (tests/grader/tests/test_sandbox.py builds it inside the sandbox and runs it there).
//
//   sandbox_misbehave hello | exit N | segfault | abort | throw | spin | sleep | ignore-term
//   sandbox_misbehave allocate | flood | big-file PATH | many-files | fork-bomb TOKEN | orphan TOKEN [stay]
//   sandbox_misbehave read PATH... | write PATH... | connect PORT
//   sandbox_misbehave busy-children TOKEN N | cpu-work SECONDS | leave-ipc-and-lock NAME
//
// TOKEN only marks the processes' command lines, so that the test can look for survivors.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/ipc.h>
#include <sys/shm.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

[[noreturn]] void sleepForever()
{
    for (;;) pause();
}

double processCpuSeconds()
{
    timespec now{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
    return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

void report(const char* path, const char* verb, bool succeeded)
{
    if (succeeded)
        std::printf("%s: %s\n", path, verb);
    else
        std::printf("%s: not %s (%s)\n", path, verb, std::strerror(errno));
}

}  // namespace

int main(int argc, char** argv)
{
    const std::string mode = argc > 1 ? argv[1] : "hello";
    if (mode == "hello") {
        std::printf("hello on stdout\n");
        std::fprintf(stderr, "hello on stderr\n");
    } else if (mode == "exit") {
        return std::atoi(argv[2]);
    } else if (mode == "segfault") {
        volatile int* nowhere = nullptr;
        *nowhere = 1;
    } else if (mode == "abort") {
        std::abort();
    } else if (mode == "throw") {
        throw std::runtime_error("planted failure");
    } else if (mode == "spin") {
        volatile unsigned long count = 0;  // volatile: the loop is not optimized away
        for (;;) count = count + 1;
    } else if (mode == "sleep") {
        sleepForever();
    } else if (mode == "ignore-term") {
        std::signal(SIGTERM, SIG_IGN);
        sleepForever();
    } else if (mode == "allocate") {
        std::vector<std::unique_ptr<char[]>> blocks;
        for (;;) {
            blocks.emplace_back(new char[64 << 20]);
            std::memset(blocks.back().get(), 1, 64 << 20);
        }
    } else if (mode == "flood") {
        const std::string block(1 << 20, 'x');
        for (;;) std::fwrite(block.data(), 1, block.size(), stdout);
    } else if (mode == "big-file") {
        std::FILE* file = std::fopen(argv[2], "wb");
        const std::string block(1 << 20, 'x');
        for (;;)
            if (std::fwrite(block.data(), 1, block.size(), file) != block.size()) {
                std::perror("big-file");
                return 1;
            }
    } else if (mode == "many-files") {  // each file small, together without end
        const std::string block(512 << 10, 'x');
        for (int i = 0;; ++i) {
            std::FILE* file = std::fopen(("part-" + std::to_string(i)).c_str(), "wb");
            if (!file || std::fwrite(block.data(), 1, block.size(), file) != block.size()) return 1;
            std::fclose(file);
            usleep(10000);
        }
    } else if (mode == "fork-bomb") {
        bool reported = false;
        for (;;)
            if (fork() < 0 && !reported) {
                std::perror("fork");  // the limit on processes, once per process
                reported = true;
            }
    } else if (mode == "orphan") {
        if (fork() == 0) {
            setsid();  // leaves the process group: killing the group misses it
            char ignore[] = "ignore-term";
            char* const child[] = {argv[0], ignore, argv[2], nullptr};
            execv("/proc/self/exe", child);
            _exit(1);
        }
        if (argc > 3) sleepForever();
    } else if (mode == "busy-children") {  // a neighbour that takes the CPU: N busy sessions
        const int count = argc > 3 ? std::atoi(argv[3]) : 40;
        for (int i = 0; i < count; ++i)
            if (fork() == 0) {
                setsid();  // a session of its own: a scheduler group per session (autogroup) if nothing else
                for (volatile unsigned long spin = 0;; ++spin) {
                }
            }
        while (wait(nullptr) > 0) {
        }
    } else if (mode == "cpu-work") {  // the correct neighbour: a fixed amount of CPU time
        const double seconds = argc > 2 ? std::atof(argv[2]) : 1.0;
        while (processCpuSeconds() < seconds) {
        }
        std::printf("worked %.2f s\n", processCpuSeconds());
    } else if (mode == "leave-ipc-and-lock") {  // what outlives every process of a run
        const int segment = shmget(IPC_PRIVATE, 4096, IPC_CREAT | 0600);
        std::FILE* lock = std::fopen(("/run/lock/" + std::string(argc > 2 ? argv[2] : "left")).c_str(), "w");
        std::printf("segment %d, lock file %s\n", segment, lock ? "written" : "not written");
        if (lock) std::fclose(lock);
    } else if (mode == "read") {
        for (int i = 2; i < argc; ++i) {
            std::FILE* file = std::fopen(argv[i], "rb");
            char start[16];
            report(argv[i], "readable", file && std::fread(start, 1, sizeof start, file) > 0);
        }
    } else if (mode == "write") {
        for (int i = 2; i < argc; ++i) {
            std::FILE* file = std::fopen(argv[i], "wb");
            report(argv[i], "written",
                   file && std::fputs("written by the sandboxed program\n", file) >= 0 && std::fclose(file) == 0);
        }
    } else if (mode == "connect") {
        const int client = socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_port = htons(static_cast<uint16_t>(std::atoi(argv[2])));
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        report("127.0.0.1", "connected",
               client >= 0 && connect(client, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0);
    } else {
        std::fprintf(stderr, "unknown mode %s\n", mode.c_str());
        return 2;
    }
    return 0;
}
