// Weave time alone on regular box surfaces of about 1k, 10k, 100k and 1M hexes.
// Prints a Markdown table: hexes, seconds, hexes per second, peak memory and
// bytes per hex (each size runs in its own process so peaks do not mix).
// The CPU time of the fastest run is printed next to its wall time: when the
// two differ, other processes were taking the CPU (this machine is shared).
//
// usage: bench_weave [--repeat R] [N ...]   (N: box side; default 10 22 47 100)
#include <CGAL/Whisker_weaving/generators.h>
#include <CGAL/Whisker_weaving/weave.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

using namespace CGAL::Whisker_weaving;

namespace {
struct Row {
  double seconds, cpu_seconds, quads, hexes, peak_mb, base_mb;
  int complete;
};
double cpu_seconds() {  // user + system time of this process
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}
long maxrss_kb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sides;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) repeat = std::atoi(argv[++i]);
    else sides.push_back(std::atoi(argv[i]));
  }
  if (sides.empty()) sides = {10, 22, 47, 100};
  std::printf("| box | quads | hexes | weave s (best of %d) | cpu s | hexes/s | peak MB | bytes/hex | s per (hex) vs smallest |\n",
              repeat);
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  double first_rate = 0;
  for (int n : sides) {
    int fd[2];
    if (pipe(fd) != 0) return 1;
    pid_t pid = fork();
    if (pid == 0) {
      close(fd[0]);
      Row r{};
      Quad_surface s = make_box_surface(n, n, n);
      r.base_mb = maxrss_kb() / 1024.0;
      r.seconds = 1e30;
      for (int k = 0; k < repeat; ++k) {
        const double c0 = cpu_seconds();
        auto t0 = std::chrono::steady_clock::now();
        Weave_result w = weave(s, Default_weaving_policy());
        double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (sec < r.seconds) {
          r.seconds = sec;
          r.cpu_seconds = cpu_seconds() - c0;
        }
        r.hexes = double(w.mesh.hexes.size());
        r.complete = w.report.complete;
      }
      r.quads = double(s.quads.size());
      r.peak_mb = maxrss_kb() / 1024.0;
      if (write(fd[1], &r, sizeof r) != sizeof r) _exit(1);
      _exit(0);
    }
    close(fd[1]);
    Row r{};
    if (read(fd[0], &r, sizeof r) != sizeof r) return 1;
    close(fd[0]);
    int st = 0;
    waitpid(pid, &st, 0);
    double rate = r.hexes / r.seconds;
    if (first_rate == 0) first_rate = rate;
    std::printf("| %d^3 | %.0f | %.0f%s | %.4f | %.4f | %.0f | %.0f | %.0f | %.2f |\n", n, r.quads, r.hexes,
                r.complete ? "" : " (incomplete)", r.seconds, r.cpu_seconds, rate, r.peak_mb,
                (r.peak_mb - r.base_mb) * 1048576.0 / r.hexes, first_rate / rate);
    std::fflush(stdout);
  }
  return 0;
}
