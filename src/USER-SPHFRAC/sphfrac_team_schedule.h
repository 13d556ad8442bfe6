/* -*- c++ -*- ----------------------------------------------------------
   USER-SPHFRAC: the work sharing of one parallel region of pair_style
   sphfrac/omp, made for a machine whose cores are shared with other work.

   A region is a fixed sequence of stages that every thread of the team
   walks through.  A stage is either
     blocks   n independent items in blocks, taken in order from a shared
              counter by whichever thread is free (a thread that is late or
              preempted is not waited for: the others take its blocks), or
     pieces   a fixed number of pieces (the per-thread partial sums of the
              pair loops: piece p is always the same range and writes the
              same partial array, whichever thread runs it, so the results
              do not depend on the schedule); thread t tries piece t first,
              then takes any piece nobody has started.
   wait(st) holds a thread until every block or piece of stage st is done,
   barrier(k, n) until the n threads of the team have reached it.  Waiting spins for a short
   time and then sleeps on a condition variable, so that a waiting thread
   gives its core to the thread it waits for, or to other work, instead of
   burning it (OMP_WAIT_POLICY=active keeps spinning, passive sleeps at once).

   Plain C++11 threads primitives: usable with OpenMP threads or std::thread.
------------------------------------------------------------------------- */

#ifndef SPHFRAC_TEAM_SCHEDULE_H
#define SPHFRAC_TEAM_SCHEDULE_H

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace SPHFRAC_NS {

// how a thread waits for the others
enum class TeamWait {
  BRIEF_SPIN,    // spin up to TeamSchedule::spin_time, then sleep (default)
  SPIN,          // spin (yielding now and then) until ready: OMP_WAIT_POLICY=active
  SLEEP          // sleep at once: OMP_WAIT_POLICY=passive
};

// the wait policy for the value of OMP_WAIT_POLICY (nullptr: not set); case-insensitive as in
// the OpenMP specification, anything else gives the default
inline TeamWait team_wait_from_env(const char *omp_wait_policy)
{
  if (!omp_wait_policy) return TeamWait::BRIEF_SPIN;
  std::string v(omp_wait_policy);
  for (auto &c : v) c = (char) std::tolower((unsigned char) c);
  if (v == "active") return TeamWait::SPIN;
  if (v == "passive") return TeamWait::SLEEP;
  return TeamWait::BRIEF_SPIN;
}

// piece p of n items split into npieces contiguous pieces of 1 + n / npieces items (the last ones
// shorter or empty): the split of LAMMPS' loop_setup_thr(), so that piece p of a thread count
// is the range thread p had with fixed chunks
inline void team_piece_range(int p, int n, int npieces, int &from, int &to)
{
  const int delta = 1 + n / npieces;
  from = std::min(p * delta, n);
  to = std::min(from + delta, n);
}

class TeamSchedule {
 public:
  static constexpr int MAX_STAGES = 8;
  // default time a waiting thread spins before it sleeps: about the wake-up latency of a sleeping
  // thread, so that on a quiet machine short waits cost no wake-up
  static constexpr std::chrono::microseconds SPIN_TIME{100};

  // before the parallel region (one thread): all stages empty, for at most max_pieces pieces a stage
  void begin(int max_pieces, TeamWait policy)
  {
    if (max_pieces > npieces_cap) {
      taken.reset(new std::atomic<int>[(size_t) MAX_STAGES * max_pieces]);
      npieces_cap = max_pieces;
    }
    wait_policy = policy;
    for (int s = 0; s < MAX_STAGES; s++) {
      stage[s].next.store(0);
      stage[s].done.store(0);
      stage[s].total.store(-1);
      stage[s].arrived.store(0);
      for (int p = 0; p < npieces_cap; p++) taken[(size_t) s * npieces_cap + p].store(0);
    }
  }

  // stage st: items 0 .. n-1 in blocks of `block` items (the last one shorter); f(from, to) for
  // every block this thread takes.  Returns when no block is left to take (others may still be
  // running theirs: wait(st) for those)
  template <class F> void blocks(int st, int n, int block, F &&f)
  {
    Stage &S = stage[st];
    const int nblocks = (n > 0) ? (n + block - 1) / block : 0;
    S.total.store(nblocks);
    for (int b = S.next.fetch_add(1); b < nblocks; b = S.next.fetch_add(1)) {
      f(b * block, std::min(n, (b + 1) * block));
      finished(S, nblocks);
    }
  }

  // stage st: pieces 0 .. npieces-1 (npieces <= max_pieces of begin()), each run once, f(p), by
  // the first thread that takes it: thread tid tries piece tid % npieces first, then the following
  // ones (a team smaller than npieces still runs them all)
  template <class F> void pieces(int st, int npieces, int tid, F &&f)
  {
    Stage &S = stage[st];
    S.total.store(npieces);
    std::atomic<int> *flag = taken.get() + (size_t) st * npieces_cap;
    for (int k = 0; k < npieces; k++) {
      const int p = (tid + k) % npieces;
      if (flag[p].load() || flag[p].exchange(1)) continue;
      f(p);
      finished(S, npieces);
    }
  }

  // until every block or piece of stage st is done (this thread has entered st before)
  void wait(int st)
  {
    const Stage &S = stage[st];
    const int total = S.total.load();
    wait_until([&] { return S.done.load() >= total; });
  }

  // until all nteam threads of the team have called barrier(k) (k: 0 .. MAX_STAGES-1, a counter
  // of its own, apart from the stages' counters)
  void barrier(int k, int nteam)
  {
    Stage &S = stage[k];
    if (S.arrived.fetch_add(1) + 1 == nteam) notify();
    wait_until([&] { return S.arrived.load() >= nteam; });
  }

  // how many blocks and pieces of stage st are done so far
  int done(int st) const { return stage[st].done.load(); }

 private:
  struct alignas(64) Stage {
    std::atomic<int> next{0};       // next block to take
    std::atomic<int> done{0};       // blocks or pieces finished
    std::atomic<int> total{-1};     // blocks or pieces of the stage
    std::atomic<int> arrived{0};    // threads at barrier(this index)
  };
  Stage stage[MAX_STAGES];
  std::unique_ptr<std::atomic<int>[]> taken;    // pieces started, MAX_STAGES x npieces_cap
  int npieces_cap = 0;
  TeamWait wait_policy = TeamWait::BRIEF_SPIN;
  std::mutex mtx;
  std::condition_variable cv;
  std::atomic<int> sleepers{0};

  void finished(Stage &S, int total)
  {
    if (S.done.fetch_add(1) + 1 == total) notify();
  }

  // wakes the sleeping threads (a sleeper re-checks its condition under the mutex after it
  // counted itself, so no wake-up is lost)
  void notify()
  {
    if (sleepers.load() == 0) return;
    { std::lock_guard<std::mutex> lock(mtx); }
    cv.notify_all();
  }

  static void cpu_relax()
  {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#elif defined(__aarch64__)
    asm volatile("yield" ::: "memory");
#endif
  }

  template <class Ready> void wait_until(Ready ready)
  {
    if (ready()) return;
    if (wait_policy != TeamWait::SLEEP) {
      const auto t0 = std::chrono::steady_clock::now();
      for (unsigned k = 1;; k++) {
        if (ready()) return;
        cpu_relax();
        if ((k & 63) == 0) {
          if (wait_policy == TeamWait::SPIN) std::this_thread::yield();
          else if (std::chrono::steady_clock::now() - t0 > SPIN_TIME) break;
        }
      }
    }
    std::unique_lock<std::mutex> lock(mtx);
    sleepers.fetch_add(1);
    // (the timeout is a safety net only: with the seq_cst counters no wake-up is lost)
    while (!ready()) cv.wait_for(lock, std::chrono::milliseconds(2));
    sleepers.fetch_sub(1);
  }
};

}    // namespace SPHFRAC_NS

#endif
