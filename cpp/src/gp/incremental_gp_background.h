// IncrementalGP's background rebuild (refactor_lag > 0; incremental_gp.h,
// "Bounded rebuild"): the state of one rebuild in flight. Private to the gp
// sources.
#pragma once

#include <future>
#include <memory>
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

  // The log, a ring of lag + 2 entries: during the lag it grows by one per
  // update to `lag`; the replay then shrinks it by one per update.
  std::vector<Op> ring;
  std::size_t head = 0, count = 0;

  bool active = false;
  Index age = 0;                 // updates since the start
  std::future<std::unique_ptr<IncrementalGP>> result;  // the worker's fresh model
  std::unique_ptr<IncrementalGP> fresh;                // taken from `result` at age == lag
};

}  // namespace myoctl::gp
