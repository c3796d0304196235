/// @file contents.hpp
/// The checks of a checkpoint's replay section before SequenceReplay takes it: every stored
/// value against what the rest of the file declares (a file with a valid checksum can still
/// hold anything), the episode ids against the slots, and the count of sampleable sequences
/// recomputed from them.
// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "hympo/core/types.hpp"

namespace hympo::detail {

/// `r`: the io::Reader (its fail() names the file); `shape`: the replay's action space; the
/// rest as read: counters, the used slots' observations `o`, actions `c` and `d`, rewards,
/// discounts, log-probs, episode ids and masks (`m`: logits x used, or empty).
template <class R, class Shape, class O, class C, class D, class V>
void check_replay_contents(R& r, const Shape& shape, Index cap, Index len, std::int64_t head, std::int64_t ep,
                           std::int64_t valid, bool open, const O& o, const C& c, const D& d, const V& rw, const V& dc,
                           const V& lp, const std::vector<std::int64_t>& e, const ActionMask& m) {
  using S = typename V::Scalar;
  const Index used = static_cast<Index>(e.size());
  for (Index k = 0; k < m.cols(); ++k) {
    if ((m.col(k).array() > 1).any()) r.fail("the replay holds an action mask entry other than 0 or 1");
    for (int j = 0; j < shape.discrete(); ++j)
      if (m.col(k)
              .segment(shape.offsets()[static_cast<std::size_t>(j)], shape.choices(static_cast<std::size_t>(j)))
              .isZero())
        r.fail("the replay holds an action mask with no valid choice in dimension " + std::to_string(j));
  }
  // Every stored value against what the rest of the file declares: a file with a valid
  // checksum can still hold anything.
  if (!o.allFinite()) r.fail("the replay holds a non-finite observation");
  // A slot holds a transition when the next slot is of the same episode (an episode's last
  // observation has none, and its storage is never written): those are checked.
  const std::int64_t first = head - static_cast<std::int64_t>(used);
  for (std::int64_t g = first; g + 1 < head; ++g) {
    const Index k = static_cast<Index>(g % cap);
    if (e[static_cast<std::size_t>(k)] != e[static_cast<std::size_t>((g + 1) % cap)]) continue;
    if (shape.continuous() > 0)
      if (!c.col(k).allFinite()) r.fail("the replay holds a non-finite continuous action");
    for (int j = 0; j < shape.discrete(); ++j)
      if (d(j, k) < 0 || d(j, k) >= shape.choices(static_cast<std::size_t>(j)))
        r.fail("the replay holds discrete action " + std::to_string(d(j, k)) + " in dimension " + std::to_string(j) +
               ", which has " + std::to_string(shape.choices(static_cast<std::size_t>(j))) + " choices");
      else if (m.size() > 0 && m(shape.offsets()[static_cast<std::size_t>(j)] + d(j, k), k) == 0)
        r.fail("the replay holds discrete action " + std::to_string(d(j, k)) + " in dimension " + std::to_string(j) +
               ", which its state's action mask forbids");
    if (!std::isfinite(rw(k)) || !std::isfinite(lp(k))) r.fail("the replay holds a non-finite reward or log-prob");
    if (!(dc(k) >= S(0) && dc(k) <= S(1))) r.fail("the replay holds a discount outside [0, 1]");
  }
  // Episode ids rise along the stored slots (oldest first) up to the latest episode.
  const std::int64_t lo = head - static_cast<std::int64_t>(used);
  for (std::int64_t g = lo; g < head; ++g) {
    const std::int64_t id = e[static_cast<std::size_t>(g % cap)];
    if (id < 0 || id > ep || (g > lo && id < e[static_cast<std::size_t>((g - 1) % cap)]))
      r.fail("the replay's episode ids are inconsistent with its slots");
  }
  if (used > 0 && e[static_cast<std::size_t>((head - 1) % cap)] != ep)
    r.fail("the replay's latest slot is not of its latest episode");
  // The stored count of sampleable sequences is recomputed from the slots (sampling relies on
  // it): a file whose count disagrees with its slots is refused.
  std::int64_t count = 0;
  for (std::int64_t g = lo; g + 1 < head; ++g) {
    const std::int64_t id = e[static_cast<std::size_t>(g % cap)];
    if (id != e[static_cast<std::size_t>((g + 1) % cap)]) continue;  // an episode's last slot
    count += (g + len < head || !open || id != ep) ? 1 : 0;
  }
  if (count != valid)
    r.fail("the replay declares " + std::to_string(valid) + " sampleable sequences, its slots hold " +
           std::to_string(count));
}

}  // namespace hympo::detail
