// nanoflann lives in this file only (STYLE.md: third-party code stays in its room).
#include "onering/core/knn_index.hpp"

#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"

#include <nanoflann.hpp>

#include <algorithm>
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

std::size_t KnnIndex::nearest(const Eigen::Vector3d& q, std::size_t k, std::uint32_t* idx, double* dist2) const {
  if (k == 0 || size() == 0) return 0;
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
  std::vector<std::uint32_t> idx_heap;
  std::vector<double> d2_heap;
  std::uint32_t* ib = idx_buf;
  double* db = d2_buf;
  if (k > kStackMax) {
    idx_heap.resize(k + 1);
    d2_heap.resize(k + 1);
    ib = idx_heap.data();
    db = d2_heap.data();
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
