// Realisations of same-position ensembles (src/force_ensemble.h), kept for the next analysis of
// the same walls.
//
// Why a store: an exponent scan (src/exponent_scan.h) runs the analyser once per (R*_max,
// estimator) on one set of walls. The interval model and the nulls are functions of the walls
// alone, and realisation k is always stream (seed, base + k), so every row drew the very same
// fields again. On a 10⁶-particle cube's six walls the interval model's 200 FFT draws took more
// than 12 minutes per row (dem/NOTES.md, session 10). Drawn once and kept, each field costs its
// draw once per scan; a kept field is the drawn one, so every byte of a study stays the same.
// A byte budget bounds the store: past it, fields are drawn again and not kept (the same bytes,
// only slower).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <tuple>
#include <vector>

#include "src/force_ensemble.h"

namespace granforce {

class RealisationStore {
 public:
  explicit RealisationStore(std::size_t max_bytes) : max_bytes_(max_bytes) {}
  RealisationStore(const RealisationStore&) = delete;
  RealisationStore& operator=(const RealisationStore&) = delete;

  // Realisation `stream` of `model` under `seed`: the kept one, or a new draw from
  // make_stream(seed, stream), kept while the budget lasts. Safe to call from several threads.
  // The model is named by its address: keep it alive, and unchanged, as long as the store.
  std::vector<Eigen::VectorXd> draw(const ForceEnsemble& model, std::uint64_t seed, std::uint64_t stream);

  std::size_t bytes() const;   // held now
  long kept() const;           // realisations held
  long reused() const;         // draws answered from the store
  long redrawn() const;        // draws made because the budget was spent

 private:
  using Key = std::tuple<const ForceEnsemble*, std::uint64_t, std::uint64_t>;
  std::size_t max_bytes_;
  mutable std::mutex mutex_;
  std::map<Key, std::vector<Eigen::VectorXd>> fields_;
  std::size_t bytes_ = 0;
  long reused_ = 0, redrawn_ = 0;
};

}  // namespace granforce
