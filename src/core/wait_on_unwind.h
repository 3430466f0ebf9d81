// SPDX-License-Identifier: GPL-3.0-or-later
// Tasks that use a stack frame must be done before an exception leaves it.
#pragma once
#include <tbb/task_group.h>

#include <exception>

namespace hatch3d::core {

// Input: a task group whose tasks use the enclosing frame. Output: when the frame is left by an
// exception, the group's pending tasks cancelled and its running ones waited for (an error of
// theirs is dropped: the first one is on its way); on a normal exit nothing (wait explicitly).
struct WaitOnUnwind {
  tbb::task_group& group;
  ~WaitOnUnwind() {
    if (std::uncaught_exceptions() > 0) {
      group.cancel();
      try {
        group.wait();
      } catch (...) {
      }
    }
  }
};

}  // namespace hatch3d::core
