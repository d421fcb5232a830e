/* startup_probe: runs one command (stdout and stderr to /dev/null) and prints its wall time in nanoseconds,
 * its user + system CPU time in nanoseconds, its peak resident set in KiB and its exit status, on one line.
 * For bench/startup_bench.cc, which could not measure the peak itself: Linux carries a process's peak RSS
 * across fork and exec, so a child of the (larger) benchmark would start at the benchmark's peak. This
 * program is linked statically and tiny, so the command's figure is its own. startup_probe COMMAND [ARGS...]
 */
#include <fcntl.h>
#include <stdio.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static long long Nanoseconds(const struct timespec* t) {
  return (long long)t->tv_sec * 1000000000LL + t->tv_nsec;
}

static long long CpuNanoseconds(const struct rusage* u) {
  return ((long long)u->ru_utime.tv_sec + u->ru_stime.tv_sec) * 1000000000LL +
         ((long long)u->ru_utime.tv_usec + u->ru_stime.tv_usec) * 1000LL;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: startup_probe COMMAND [ARGS...]\n");
    return 2;
  }
  struct timespec start, end;
  clock_gettime(CLOCK_MONOTONIC, &start);
  const pid_t pid = fork();
  if (pid < 0) {
    perror("startup_probe: fork");
    return 2;
  }
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    if (null >= 0) {
      dup2(null, STDOUT_FILENO);
      dup2(null, STDERR_FILENO);
    }
    execv(argv[1], argv + 1);
    _exit(127);
  }
  int status = 0;
  struct rusage usage;
  if (wait4(pid, &status, 0, &usage) < 0) {
    perror("startup_probe: wait4");
    return 2;
  }
  clock_gettime(CLOCK_MONOTONIC, &end);
  printf("%lld %lld %ld %d\n", Nanoseconds(&end) - Nanoseconds(&start), CpuNanoseconds(&usage),
         usage.ru_maxrss, WIFEXITED(status) ? WEXITSTATUS(status) : -1);
  return 0;
}
