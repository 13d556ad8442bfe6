// The work sharing of pair_style sphfrac/omp's parallel regions (sphfrac_team_schedule.h), driven by
// std::thread so that it runs with or without OpenMP: every block and piece done exactly once, a
// thread that starts late does not hold up the others (they take its piece), barriers and waits
// hold until the work is done, for each wait policy, and OMP_WAIT_POLICY read as OpenMP reads it.
#include "sphfrac_team_schedule.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>
#include <vector>

using namespace SPHFRAC_NS;

namespace {

const TeamWait POLICIES[] = {TeamWait::BRIEF_SPIN, TeamWait::SPIN, TeamWait::SLEEP};

// runs body(tid) on nthreads std::threads
template <class F> void run_team(int nthreads, F body)
{
  std::vector<std::thread> team;
  for (int t = 0; t < nthreads; t++) team.emplace_back([&body, t] { body(t); });
  for (auto &th : team) th.join();
}

}    // namespace

TEST(TeamSchedule, PieceRangesAreTheFixedChunksOfLoopSetupThr)
{
  for (int n : {0, 1, 5, 40000, 40001}) {
    for (int np : {1, 2, 3, 7}) {
      int expect_from = 0;
      for (int p = 0; p < np; p++) {
        int from, to;
        team_piece_range(p, n, np, from, to);
        // LAMMPS' fixed chunk of thread p: 1 + n / np items from p * (1 + n / np), clipped to n
        const int delta = 1 + n / np;
        EXPECT_EQ(from, std::min(p * delta, n));
        EXPECT_EQ(to, std::min(std::min(p * delta, n) + delta, n));
        EXPECT_EQ(from, expect_from);
        expect_from = to;
      }
      EXPECT_EQ(expect_from, n);
    }
  }
}

TEST(TeamSchedule, EveryBlockAndPieceOnceThenTheNextStageSeesThemAll)
{
  for (TeamWait policy : POLICIES) {
    const int nthreads = 3, n = 10007, npieces = 5;
    TeamSchedule team;
    std::vector<std::atomic<int>> hits(n);
    std::vector<std::atomic<int>> piece_hits(npieces);
    std::atomic<int> incomplete_seen{0};
    for (int rep = 0; rep < 3; rep++) {    // the same schedule object, region after region
      for (auto &h : hits) h.store(0);
      for (auto &h : piece_hits) h.store(0);
      team.begin(nthreads, policy);
      run_team(nthreads, [&](int tid) {
        team.blocks(0, n, 64, [&](int from, int to) {
          for (int i = from; i < to; i++) hits[i].fetch_add(1);
        });
        team.wait(0);
        // after the wait every item of stage 0 is done, whoever did it
        for (int i = 0; i < n; i++)
          if (hits[i].load() != 1) incomplete_seen.fetch_add(1);
        team.pieces(1, npieces, tid, [&](int p) { piece_hits[p].fetch_add(1); });
        team.barrier(2, nthreads);
      });
      for (int i = 0; i < n; i++) ASSERT_EQ(hits[i].load(), 1) << "item " << i;
      for (int p = 0; p < npieces; p++) EXPECT_EQ(piece_hits[p].load(), 1) << "piece " << p;
      EXPECT_EQ(team.done(0), (n + 63) / 64);
      EXPECT_EQ(team.done(1), npieces);
    }
    EXPECT_EQ(incomplete_seen.load(), 0);
  }
}

TEST(TeamSchedule, EmptyStagesDoNotWait)
{
  TeamSchedule team;
  const int nthreads = 2;
  team.begin(nthreads, TeamWait::BRIEF_SPIN);
  int calls = 0;
  run_team(nthreads, [&](int tid) {
    team.blocks(0, 0, 16, [&](int, int) { calls++; });
    team.wait(0);
    team.pieces(1, 0, tid, [&](int) { calls++; });
    team.wait(1);
    team.barrier(2, nthreads);
  });
  EXPECT_EQ(calls, 0);
}

TEST(TeamSchedule, ALateThreadsPieceIsTakenByTheOthers)
{
  // thread 2 starts only after threads 0 and 1 have passed wait(): with fixed chunks they would
  // wait for it (here: until the 20 s guard below), with the schedule they take its piece
  for (TeamWait policy : POLICIES) {
    const int nthreads = 3;
    TeamSchedule team;
    team.begin(nthreads, policy);
    std::vector<int> ran_by(nthreads, -1);
    std::atomic<int> passed{0};
    std::promise<void> others_done;
    std::shared_future<void> go = others_done.get_future().share();
    bool guard_expired = false;
    run_team(nthreads, [&](int tid) {
      if (tid == 2) guard_expired = (go.wait_for(std::chrono::seconds(20)) != std::future_status::ready);
      team.pieces(0, nthreads, tid, [&](int p) { ran_by[p] = tid; });
      team.wait(0);
      if (tid != 2 && passed.fetch_add(1) + 1 == 2) others_done.set_value();
      team.barrier(1, nthreads);
    });
    EXPECT_FALSE(guard_expired);
    EXPECT_NE(ran_by[2], 2);
    for (int p = 0; p < nthreads; p++) EXPECT_GE(ran_by[p], 0);
  }
}

TEST(TeamSchedule, BarrierHoldsUntilEveryThreadArrived)
{
  for (TeamWait policy : POLICIES) {
    const int nthreads = 4;
    TeamSchedule team;
    team.begin(nthreads, policy);
    std::atomic<int> arrived{0};
    std::atomic<int> early{0};
    run_team(nthreads, [&](int tid) {
      // the last thread comes 30 ms late: long enough that the others sleep (BRIEF_SPIN, SLEEP)
      if (tid == nthreads - 1) std::this_thread::sleep_for(std::chrono::milliseconds(30));
      arrived.fetch_add(1);
      team.barrier(0, nthreads);
      if (arrived.load() != nthreads) early.fetch_add(1);
    });
    EXPECT_EQ(early.load(), 0);
  }
}

TEST(TeamSchedule, WaitPolicyFromOmpWaitPolicy)
{
  EXPECT_EQ(team_wait_from_env(nullptr), TeamWait::BRIEF_SPIN);
  EXPECT_EQ(team_wait_from_env("active"), TeamWait::SPIN);
  EXPECT_EQ(team_wait_from_env("ACTIVE"), TeamWait::SPIN);
  EXPECT_EQ(team_wait_from_env("Passive"), TeamWait::SLEEP);
  EXPECT_EQ(team_wait_from_env(""), TeamWait::BRIEF_SPIN);
  EXPECT_EQ(team_wait_from_env("spin"), TeamWait::BRIEF_SPIN);
}
