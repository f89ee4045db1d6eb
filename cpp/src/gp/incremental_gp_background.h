// IncrementalGP's background rebuild (refactor_lag > 0; incremental_gp.h,
// "Bounded rebuild"): the state of one rebuild in flight. Private to the gp
// sources.
#pragma once

#include <condition_variable>
#include <future>
#include <memory>
#include <mutex>
#include <vector>

#include "myoctl/gp/incremental_gp.h"
#include "myoctl/gp/kernel.h"

namespace myoctl::gp {

struct IncrementalGP::RefactorJob {
  enum Kind : int { kAdd = 0, kReplace = 1, kRemove = 2 };
  // An add/replace/remove of the live model since the start, by the
  // position its point had before it (positions, unlike slots, move the
  // same way in the live and the fresh model).
  struct Op {
    int kind = kAdd;
    Index position = 0;
    Vector x, y;
  };

  // All storage is sized once, at the model's construction: starting a
  // rebuild copies into it and logging writes into it, so neither allocates
  // (the worker thread allocates the fresh model).
  RefactorJob(const Kernel& kernel, const IncrementalGPConfig& live, Index n_inputs);

  std::unique_ptr<Kernel> kernel;  // the worker's own copy
  IncrementalGPConfig fresh_settings;
  Matrix X, Y;  // the points at the start, position order (C×D, C×M; n rows used)
  Index n = 0;

  // The worker's part: frees the last rebuild's model (the factorisation
  // the live model gave up at its swap, so that its O(N²) free is not on the
  // caller's thread), fits a fresh model of X, Y into `fresh`, then replays
  // the logged operations on it in order as they arrive, until `closing` and
  // the log is empty. An error (K_y not positive definite) reaches the
  // caller through `result`.
  void build_and_replay();

  // The log, a ring of lag + 2 entries, written by the caller's thread
  // (slot (head + count) % size) and consumed by the worker (slot head,
  // counted until it has been applied, so the two never touch one slot).
  // It holds at most the `lag` operations logged while the worker is still
  // fitting; once fitted, the worker keeps it near empty.
  std::vector<Op> ring;
  std::size_t head = 0, count = 0;  // guarded by mu
  bool closing = false;             // guarded by mu: no more operations come
  bool discard = false;             // guarded by mu: the result is not wanted (stop early)
  bool fitted = false;              // guarded by mu: `fresh` holds the fit; the worker only
                                    // touches it again to apply a logged operation
  std::mutex mu;
  std::condition_variable logged;   // count grew or closing was set

  // The fresh model: written by the worker until it is fitted and caught up
  // with the log, then taken by the caller's thread at the swap (which
  // leaves the live model's old factorisation in it, freed by the next
  // worker or the destructor).
  std::unique_ptr<IncrementalGP> fresh;

  bool active = false;
  Index age = 0;              // updates since the start
  std::future<void> result;   // the worker's end (and its error, if any)
};

}  // namespace myoctl::gp
