#include "tribomc/ensemble/accumulators.hpp"

#include "tribomc/solver/result.hpp"

namespace tribomc::ensemble {

Accumulators::Accumulators(int scalars, int n_cls)
    : n_scalars(scalars),
      n_classes(n_cls),
      all(static_cast<std::size_t>(scalars)),
      by_class(static_cast<std::size_t>(scalars * n_cls)),
      classes(n_cls) {}

void Accumulators::add(int status, int orbit, const double* values) {
    if (status < 0) return;
    if (status != 0) {
        ++failed;
        classes.add(static_cast<int>(solver::OrbitClass::failed));
        return;
    }
    ++ok;
    classes.add(orbit);
    const bool in_range = orbit >= 0 && orbit < n_classes;
    for (int j = 0; j < n_scalars; ++j) {
        all[static_cast<std::size_t>(j)].add(values[j]);
        if (in_range) by_class[static_cast<std::size_t>(orbit * n_scalars + j)].add(values[j]);
    }
}

void Accumulators::merge(const Accumulators& o) {
    for (std::size_t j = 0; j < all.size(); ++j) all[j].merge(o.all[j]);
    for (std::size_t j = 0; j < by_class.size(); ++j) by_class[j].merge(o.by_class[j]);
    classes.merge(o.classes);
    ok += o.ok;
    failed += o.failed;
}

namespace {
void merge_op(void* in, void* inout, int* len, MPI_Datatype*) {
    uq::merge_moments_flat(static_cast<const double*>(in), static_cast<double*>(inout),
                           static_cast<std::size_t>(*len));
}
}  // namespace

void Accumulators::reduce(MPI_Comm comm, int root) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    MPI_Datatype moments_type;
    MPI_Type_contiguous(uq::kMomentsDoubles, MPI_DOUBLE, &moments_type);
    MPI_Type_commit(&moments_type);
    MPI_Op op;
    MPI_Op_create(&merge_op, /*commute=*/1, &op);
    std::vector<uq::Moments> m(all);
    m.insert(m.end(), by_class.begin(), by_class.end());
    std::vector<uq::Moments> out(m.size());
    MPI_Reduce(m.data(), out.data(), static_cast<int>(m.size()), moments_type, op, root, comm);
    std::vector<std::int64_t> c(classes.counts);
    c.push_back(classes.ignored);
    c.push_back(ok);
    c.push_back(failed);
    std::vector<std::int64_t> cout(c.size());
    MPI_Reduce(c.data(), cout.data(), static_cast<int>(c.size()), MPI_INT64_T, MPI_SUM, root, comm);
    MPI_Op_free(&op);
    MPI_Type_free(&moments_type);
    if (rank != root) return;
    std::copy(out.begin(), out.begin() + static_cast<long>(all.size()), all.begin());
    std::copy(out.begin() + static_cast<long>(all.size()), out.end(), by_class.begin());
    const auto K = classes.counts.size();
    std::copy(cout.begin(), cout.begin() + static_cast<long>(K), classes.counts.begin());
    classes.ignored = cout[K];
    ok = cout[K + 1];
    failed = cout[K + 2];
}

}  // namespace tribomc::ensemble
