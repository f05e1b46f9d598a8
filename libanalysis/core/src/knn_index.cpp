// nanoflann lives in this file only (STYLE.md: third-party code stays in its room).
#include "onering/core/knn_index.hpp"

#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>
#include <vector>
#include <string>

namespace onering {

namespace {
struct CloudAdaptor {
  std::span<const Eigen::Vector3d> pts;
  [[nodiscard]] std::size_t kdtree_get_point_count() const { return pts.size(); }
  [[nodiscard]] double kdtree_get_pt(std::size_t i, std::size_t dim) const {
    return pts[i][static_cast<Eigen::Index>(dim)];
  }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3,
                                                 std::uint32_t>;
constexpr std::size_t kLeafSize = 10;

// nanoflann's KNNResultSet keeps its k results sorted as they arrive: O(k) per insertion. For
// the hundreds of neighbours of the noise refit's jets that was a third of a noisy cloud's time.
// This set keeps a max-heap on (distance, arrival) instead, O(log k) per insertion, and sorts
// once at the end: the same neighbours in the same order, ties in arrival order as KNNResultSet
// leaves them, so the choice between the two is a matter of speed only.
class HeapKnnResultSet {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;
  struct Entry {
    double dist;
    std::size_t arrival;
    std::uint32_t index;
  };

  HeapKnnResultSet(std::size_t capacity, std::vector<Entry>& heap) : capacity_(capacity), heap_(heap) {
    heap_.clear();
  }
  [[nodiscard]] std::size_t size() const { return heap_.size(); }
  [[nodiscard]] bool full() const { return heap_.size() == capacity_; }
  bool addPoint(double dist, std::uint32_t index) {
    const Entry e{dist, arrivals_++, index};
    if (heap_.size() == capacity_) {
      // nanoflann compares against the worst distance once per leaf, so a point may come in
      // no nearer than the current worst: KNNResultSet drops it, and so does this set.
      if (!(dist < heap_.front().dist)) return true;
      std::pop_heap(heap_.begin(), heap_.end(), before);
      heap_.back() = e;
    } else {
      heap_.push_back(e);
    }
    std::push_heap(heap_.begin(), heap_.end(), before);
    return true;
  }
  [[nodiscard]] double worstDist() const {
    return full() ? heap_.front().dist : std::numeric_limits<double>::max();
  }
  // Nearest first into idx / dist2; returns the count.
  std::size_t sorted_into(std::uint32_t* idx, double* dist2) {
    std::sort_heap(heap_.begin(), heap_.end(), before);
    for (std::size_t j = 0; j < heap_.size(); ++j) idx[j] = heap_[j].index, dist2[j] = heap_[j].dist;
    return heap_.size();
  }

 private:
  struct Before {  // a function object, so that the heap algorithms inline it
    bool operator()(const Entry& a, const Entry& b) const {
      return a.dist < b.dist || (a.dist == b.dist && a.arrival < b.arrival);
    }
  };
  static constexpr Before before{};
  std::size_t capacity_;
  std::vector<Entry>& heap_;
  std::size_t arrivals_ = 0;
};

// From this many results on, the heap is used. Measured on the referee's fandisk noise_high
// (100k points, `onering normals`, 3 alternating pairs against sorted insertion throughout): from
// 48 on, 0.99x the time; from 200 on, 0.95x (the heap loses on the 50-100 of the retries and the
// gate's region, and wins on the refit's 300-800).
constexpr std::size_t kHeapFrom = 200;

// Per-thread buffers of the large queries, grown once (no allocation per point).
struct LargeQueryBuffers {
  std::vector<HeapKnnResultSet::Entry> heap;
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
};
LargeQueryBuffers& large_query_buffers() {
  thread_local LargeQueryBuffers b;
  return b;
}
}  // namespace

struct KnnIndex::Impl {
  CloudAdaptor cloud;
  Tree tree;
  explicit Impl(std::span<const Eigen::Vector3d> p)
      : cloud{p}, tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(kLeafSize)) {}
};

KnnIndex::KnnIndex(std::span<const Eigen::Vector3d> points) : impl_(std::make_unique<Impl>(points)) {}
KnnIndex::~KnnIndex() = default;
KnnIndex::KnnIndex(KnnIndex&&) noexcept = default;
KnnIndex& KnnIndex::operator=(KnnIndex&&) noexcept = default;

std::size_t KnnIndex::size() const { return impl_->cloud.pts.size(); }

namespace {
// A result set for the point nearest to q inside r2: nanoflann prunes every cell beyond the best
// so far (at first r2). Asked only whether anything lies inside (first_only), the first point
// inside ends the search (addPoint returning false).
class Within {
 public:
  using DistanceType = double;
  using IndexType = std::uint32_t;
  using CountType = std::size_t;
  Within(double r2, bool first_only) : best_(r2), first_only_(first_only) {}
  [[nodiscard]] std::size_t size() const { return found_ ? 1 : 0; }
  [[nodiscard]] bool full() const { return true; }
  bool addPoint(double dist, std::uint32_t i) {
    if (dist < best_) {
      best_ = dist;
      index_ = i;
      found_ = true;
    }
    return !(first_only_ && found_);
  }
  [[nodiscard]] double worstDist() const { return best_; }
  [[nodiscard]] bool found() const { return found_; }
  [[nodiscard]] std::uint32_t index() const { return index_; }

 private:
  double best_;
  bool first_only_;
  std::uint32_t index_ = 0;
  bool found_ = false;
};
}  // namespace

bool KnnIndex::nearest_within(const Eigen::Vector3d& q, double r2, std::uint32_t& idx) const {
  if (size() == 0 || !(r2 > 0)) return false;
  Within result(r2, false);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  if (result.found()) idx = result.index();
  return result.found();
}

bool KnnIndex::any_within(const Eigen::Vector3d& q, double r2) const {
  if (size() == 0 || !(r2 > 0)) return false;
  Within result(r2, true);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.found();
}

std::size_t KnnIndex::nearest(const Eigen::Vector3d& q, std::size_t k, std::uint32_t* idx, double* dist2) const {
  if (k == 0 || size() == 0) return 0;
  if (k >= kHeapFrom) {
    HeapKnnResultSet result(k, large_query_buffers().heap);
    impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
    return result.sorted_into(idx, dist2);
  }
  nanoflann::KNNResultSet<double, std::uint32_t> result(k);
  result.init(idx, dist2);
  impl_->tree.findNeighbors(result, q.data(), nanoflann::SearchParams());
  return result.size();
}

std::size_t KnnIndex::neighbours_of(std::uint32_t i, std::size_t k, std::uint32_t* idx, double* dist2) const {
  ONERING_ASSERT(i < size());
  if (k == 0) return 0;
  // Ask for k+1 and drop i. Exact duplicates of i may tie with it at distance 0, so i is not
  // necessarily first; when i is missing (more than k+1 ties) the farthest entry is dropped.
  constexpr std::size_t kStackMax = 128;
  std::uint32_t idx_buf[kStackMax + 1];
  double d2_buf[kStackMax + 1];
  std::uint32_t* ib = idx_buf;
  double* db = d2_buf;
  if (k > kStackMax) {
    LargeQueryBuffers& b = large_query_buffers();
    if (b.idx.size() < k + 1) b.idx.resize(k + 1), b.d2.resize(k + 1);
    ib = b.idx.data();
    db = b.d2.data();
  }
  const std::size_t found = nearest(impl_->cloud.pts[i], k + 1, ib, db);
  std::size_t out = 0;
  bool skipped = false;
  for (std::size_t j = 0; j < found && out < k; ++j) {
    if (!skipped && ib[j] == i) {
      skipped = true;
      continue;
    }
    idx[out] = ib[j];
    dist2[out] = db[j];
    ++out;
  }
  return std::min(out, size() - 1);
}

KnnTable compute_knn(const KnnIndex& index, std::size_t k, const RunControl& control) {
  const std::size_t n = index.size();
  if (k >= n)
    throw ParameterError("k = " + std::to_string(k) + " needs at least " + std::to_string(k + 1) + " points, have " +
                         std::to_string(n));
  KnnTable table;
  table.k = k;
  table.indices.resize(n * k);
  table.dist2.resize(n * k);
  parallel_for(
      n, control,
      [&](std::size_t i, int /*thread*/) {
        index.neighbours_of(static_cast<std::uint32_t>(i), k, table.indices.data() + i * k, table.dist2.data() + i * k);
      },
      1024);
  return table;
}

}  // namespace onering
