#include "src/realisation_store.h"

#include "src/rng.h"

namespace granforce {

std::vector<Eigen::VectorXd> RealisationStore::draw(const ForceEnsemble& model, std::uint64_t seed,
                                                    std::uint64_t stream) {
  const Key key{&model, seed, stream};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = fields_.find(key); it != fields_.end()) {
      ++reused_;
      return it->second;
    }
  }
  Rng rng = make_stream(seed, stream);
  std::vector<Eigen::VectorXd> f = model.draw(rng);  // outside the lock: draws run in parallel
  std::size_t size = 0;
  for (const auto& v : f) size += static_cast<std::size_t>(v.size()) * sizeof(double);
  std::lock_guard<std::mutex> lock(mutex_);
  if (bytes_ + size <= max_bytes_) {
    if (fields_.emplace(key, f).second) bytes_ += size;
  } else {
    ++redrawn_;
  }
  return f;
}

std::size_t RealisationStore::bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return bytes_;
}
long RealisationStore::kept() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<long>(fields_.size());
}
long RealisationStore::reused() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reused_;
}
long RealisationStore::redrawn() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return redrawn_;
}

}  // namespace granforce
