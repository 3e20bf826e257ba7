#pragma once
// The processes of one render (docs/distributed.md). A process started by an MPI launcher
// (mpirun, srun) is one rank of a cluster; any other process is a cluster of one and never
// touches MPI. This header is the only interface to MPI: everything above it speaks of ranks,
// sums and work units.
//
// Collectives (every rank calls them, in the same order) wait by polling with short sleeps, not
// by MPI's busy wait, so that a rank that is done early leaves its cores to the ranks beside it.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

namespace prism {

// A 128-bit integer, the element of exact (fixed-point) sums.
__extension__ typedef __int128 Int128;  // (__extension__: a GNU type, which -Wpedantic would flag)

class Cluster {
 public:
  // Joins the cluster when launched by an MPI launcher (its environment says so); call once,
  // first thing in main. finish() leaves it (MPI_Finalize), abort() ends every rank at once.
  static void start(int* argc, char*** argv);
  static void finish();
  [[noreturn]] static void abort(int status);
  static const Cluster& world();

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  bool is_root() const { return rank_ == 0; }
  const std::string& host() const { return host_; }
  // "rank 1 of 3 (host)": for messages.
  std::string where() const;
  std::string host_of(int rank) const { return hosts_[std::size_t(rank)]; }

  // Element-wise sums over the ranks, in place, the result on every rank (deterministic for a
  // given size). sum_exactly_to_root sums 128-bit integers (exact, in any order) onto rank 0.
  void sum(std::span<double> values) const;
  void sum(std::span<float> values) const;
  void sum(std::span<std::int64_t> values) const;
  void sum_exactly_to_root(std::span<Int128> values) const;
  // Rank 0's bytes on every rank.
  void broadcast(std::string& bytes) const;
  // Every rank's bytes, in rank order, on every rank.
  std::vector<std::string> all_gather(const std::string& mine) const;
  // Every rank's bytes on rank 0 (other ranks get an empty list).
  std::vector<std::string> gather_to_root(const std::string& mine) const;
  // Whether any rank passed true.
  bool any(bool mine) const;
  // Seconds this rank spent waiting in collectives and for work (the communication and idle time).
  double wait_seconds() const { return wait_seconds_; }
  std::uint64_t bytes_sent() const { return bytes_sent_; }

  // Dynamic assignment of work (distributed/work_queue.h): a rank asks rank 0 for its next unit.
  struct Message {
    std::int64_t kind = 0, begin = 0, end = 0, value = 0;
  };
  Message request(const Message& request) const;
  // On rank 0: answers requests, from any rank, by `answer` until `done` says to stop (called
  // after each answer). Runs on its own thread (distributed/work_queue.h starts it).
  void serve(const std::function<Message(int rank, const Message&)>& answer, const std::function<bool()>& done) const;

 private:
  Cluster() = default;
  void wait(void* request) const;
  int rank_ = 0, size_ = 1;
  std::string host_ = "localhost";
  std::vector<std::string> hosts_{"localhost"};
  mutable double wait_seconds_ = 0.0;
  mutable std::uint64_t bytes_sent_ = 0;
};

}  // namespace prism
