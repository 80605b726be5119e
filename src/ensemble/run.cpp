#include "tribomc/ensemble/run.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "tribomc/ensemble/accumulators.hpp"
#include "tribomc/ensemble/dataset_docs.hpp"
#include "tribomc/ensemble/events.hpp"
#include "tribomc/ensemble/postpass.hpp"
#include "tribomc/ensemble/run_accuracy.hpp"
#include "tribomc/ensemble/preflight.hpp"
#include "tribomc/io/physical_h5.hpp"
#include "tribomc/io/physical_io.hpp"
#include "tribomc/ensemble/result_file.hpp"
#include "tribomc/ensemble/sampler.hpp"
#include "tribomc/ensemble/scene_source.hpp"
#include "tribomc/ensemble/sensitivity_pass.hpp"
#include "tribomc/ensemble/target.hpp"
#include "tribomc/io/scene.hpp"
#include "tribomc/io/scene_diff.hpp"
#include "tribomc/model/errors.hpp"
#include "tribomc/model/params.hpp"
#include "tribomc/model/test_models.hpp"
#include "tribomc/solver/solve.hpp"
#include "tribomc/uq/stats.hpp"

namespace tribomc::ensemble {

std::string default_output_path(const std::string& scene_path) {
    return std::filesystem::path(scene_path).stem().string() + ".h5";
}

namespace {

constexpr int kClasses = solver::kOrbitClassCount;

double peak_rss_mb() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: kilobytes
}
constexpr std::int64_t kReadBlock = 1 << 16;
constexpr double kFlushSeconds = 2.0;  // longest a computed row waits in memory before it is written

int rank_of(MPI_Comm c) {
    int r = 0;
    MPI_Comm_rank(c, &r);
    return r;
}
int size_of(MPI_Comm c) {
    int s = 1;
    MPI_Comm_size(c, &s);
    return s;
}

void bcast_string(MPI_Comm comm, std::string& s) {
    long long n = static_cast<long long>(s.size());
    MPI_Bcast(&n, 1, MPI_LONG_LONG, 0, comm);
    s.resize(static_cast<std::size_t>(n));
    if (n > 0) MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, comm);
}

/// A failure met by rank 0 during set-up, re-thrown identically on every rank so that all ranks
/// leave the collective run together (and the command line gives one exit code).
struct SetupError {
    int kind = 0;  // 0 none, 1 ConfigError, 2 other
    std::string key, value, allowed, detail;

    void capture(const ConfigError& e) {
        kind = 1;
        key = e.key();
        value = e.value();
        allowed = e.allowed();
        detail = e.what();
    }
    void capture(const std::exception& e) {
        kind = 2;
        detail = e.what();
    }
    void share(MPI_Comm comm) {
        MPI_Bcast(&kind, 1, MPI_INT, 0, comm);
        if (kind == 0) return;
        bcast_string(comm, key);
        bcast_string(comm, value);
        bcast_string(comm, allowed);
        bcast_string(comm, detail);
        if (kind == 1) throw ConfigError(key, value, allowed, detail_only());
        throw std::runtime_error(detail);
    }
    // ConfigError's what() is "key = value: detail (allowed: …)"; keep the detail part only.
    std::string detail_only() const {
        const std::string head = key + " = " + value + ": ";
        std::string d = detail.rfind(head, 0) == 0 ? detail.substr(head.size()) : detail;
        const std::string tail = " (allowed: " + allowed + ")";
        if (d.size() >= tail.size() && d.compare(d.size() - tail.size(), tail.size(), tail) == 0)
            d.resize(d.size() - tail.size());
        return d;
    }
};

/// --resume of a file made from another scene: every key that differs, with both values.
ConfigError scene_mismatch(const std::string& out, const std::string& file_scene, const std::string& scene) {
    std::string what = "the file's scene differs from this scene";
    try {
        const auto d = io::scene_differences(file_scene, scene, out + ":scene", "the scene");
        if (!d.empty())
            what = fmt::format("this scene differs from the file's in {} key{}: {}", d.size(), d.size() == 1 ? "" : "s",
                               io::describe_differences(d, "file"));
    } catch (const ConfigError&) {
        // a file scene this version cannot read as TOML: the plain statement above
    }
    return ConfigError("--resume", out,
                       "a file made from the same scene and --set values; `tribomc run " + out +
                           " --resume` continues it with its own scene",
                       what);
}

/// Evaluates one row: the scene's nominal problem with the row's inputs set, solved (or a test
/// model evaluated), into local row j of a RowBlock.
class Evaluator {
public:
    Evaluator(const io::Scene& s, const std::vector<std::string>& inputs) : base_(s.problem), inputs_(inputs), scene_(&s) {
        test_model_ = s.problem.params.kind != model::ModelKind::Bush;
        outputs_ = io::output_names(s.problem.params.kind);
        if (test_model_) {
            for (const auto& name : model::test_model_inputs(s.problem.params)) {
                int pos = -1;
                for (std::size_t k = 0; k < inputs.size(); ++k)
                    if (inputs[k] == name) pos = static_cast<int>(k);
                if (pos < 0)
                    throw ConfigError("uncertain." + name, "(absent)",
                                      "every input of the test model declared in [uncertain]");
                test_pos_.push_back(pos);
            }
        } else if (s.problem.effects.series && !s.problem.outputs.series.empty()) {
            series_ = s.problem.outputs.series;
            grid_ = s.problem.outputs.grid();
        }
        if (const char* slow = std::getenv("TRIBOMC_TEST_SLOW_RANK0")) slow_seconds_ = std::atof(slow);
    }
    const std::vector<std::string>& outputs() const { return outputs_; }
    const std::vector<std::string>& series() const { return series_; }
    const std::vector<double>& grid() const { return grid_; }
    /// The event log of the last sample evaluated (empty unless outputs.events is on).
    const std::vector<solver::Event>& events() const { return events_; }

    /// Returns true when the sample failed.
    bool operator()(const double* x, RowBlock& b, std::int64_t j, int rank) {
        const auto t0 = std::chrono::steady_clock::now();
        // Test hook (TRIBOMC_TEST_SLOW_RANK0=SECONDS): rank 0's first sample is deliberately slow,
        // to show that the other ranks keep getting chunks meanwhile.
        if (rank == 0 && slow_seconds_ > 0) {
            std::this_thread::sleep_for(std::chrono::duration<double>(slow_seconds_));
            slow_seconds_ = 0;
        }
        const std::size_t jj = static_cast<std::size_t>(j);
        bool failed = false;
        events_.clear();
        if (test_model_) {
            std::vector<double> xs;
            for (int p : test_pos_) xs.push_back(x[p]);
            const double y = model::test_model_output(base_.params, xs);
            b.scalars[0][jj] = y;
            b.status[jj] = std::isfinite(y) ? 0 : 1;
            failed = !std::isfinite(y);
            if (failed) b.set_reason(j, "non_finite_output");
            // A test model has no motion: `none`, never counted as failed.
            b.orbit[jj] = static_cast<std::int8_t>(failed ? solver::OrbitClass::failed : solver::OrbitClass::none);
        } else {
            solver::Problem p = base_;
            // Physical inputs (issue 7) are mapped through eq. 15 per sample; a row outside the
            // map's domain (e.g. a normal Omega above V_min/R1) fails with its reason.
            const std::string unmapped = io::sample_params(*scene_, inputs_, x, p.params);
            solver::SampleResult r;
            if (!unmapped.empty()) {
                r.status = solver::Status::Failed;
                r.reason = unmapped;
            } else {
                try {
                    r = solver::solve(p);
                } catch (const std::exception& e) {  // the solver should not throw; keep the run going
                    r.status = solver::Status::Failed;
                    r.reason = std::string("exception: ") + e.what();
                }
            }
            failed = !r.ok();
            b.status[jj] = failed ? 1 : 0;
            b.orbit[jj] = static_cast<std::int8_t>(failed ? solver::OrbitClass::failed : r.orbit.cls);
            store_motion(r.orbit, failed, b, j);
            if (failed) b.set_reason(j, r.reason.empty() ? std::string("failed") : r.reason);
            if (std::isnan(r.scalars.cost))  // deterministic work: steps + events (DESIGN.md)
                r.scalars.cost = static_cast<double>(r.work.steps + r.work.events);
            for (std::size_t c = 0; c < outputs_.size(); ++c) b.scalars[c][jj] = solver::get_scalar(r.scalars, outputs_[c]);
            const std::size_t T = grid_.size();
            for (std::size_t s = 0; s < series_.size(); ++s) {
                const std::vector<double>* v = r.series.get(series_[s]);
                if (v && v->size() == T) std::copy(v->begin(), v->end(), b.series[s].begin() + static_cast<long>(jj * T));
            }
            events_ = std::move(r.events);
        }
        b.seconds[jj] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return failed;
    }

private:
    // Settledness, pattern and timeline of row j (docs/classes.md §6). A sample that failed outside
    // the solver (or without a timeline) is `failed` in every window.
    static void store_motion(const solver::Orbit& o, bool failed, RowBlock& b, std::int64_t j) {
        const std::size_t jj = static_cast<std::size_t>(j), K = b.timeline.size() / b.orbit.size();
        if (K == 0) return;
        b.settled[jj] = o.settled && !failed ? 1 : 0;
        b.set_pattern(j, o.pattern);
        for (std::size_t w = 0; w < K; ++w)
            b.timeline[jj * K + w] = static_cast<std::int8_t>(
                o.timeline.size() == K ? o.timeline[w] : solver::OrbitClass::failed);
    }

    solver::Problem base_;
    std::vector<std::string> inputs_, outputs_, series_;
    std::vector<double> grid_;
    std::vector<int> test_pos_;
    const io::Scene* scene_ = nullptr;  // outlives the evaluator (run()'s scene)
    std::vector<solver::Event> events_;
    bool test_model_ = false;
    double slow_seconds_ = 0;
};

/// The result file's layout for a scene: its rows, inputs and outputs as the evaluator gives them.
Layout make_layout(const io::Scene& scene, const Sampler& sampler, const Evaluator& eval, std::int64_t events_cap) {
    Layout L;
    L.n = sampler.rows();
    L.inputs = sampler.names();
    L.scalars = eval.outputs();
    if (!eval.series().empty()) {
        L.series = eval.series();
        L.series_tau = eval.grid();
    }
    L.events = scene.problem.outputs.events;
    L.events_cap = events_cap;
    if (scene.problem.params.kind == model::ModelKind::Bush) L.timeline = scene.problem.classify.timeline;
    return L;
}

/// What differs between the file's layout `f` and this run's `r` ("" when nothing), for the
/// --resume message: with the same scene, a file made by another version may have other columns.
std::string layout_difference(const Layout& f, const Layout& r) {
    auto list = [](const std::vector<std::string>& v) {
        std::string s;
        for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
        return "[" + s + "]";
    };
    if (f.n != r.n) return fmt::format("{} rows in the file, {} here", f.n, r.n);
    if (f.inputs != r.inputs) return "inputs " + list(f.inputs) + " in the file, " + list(r.inputs) + " here";
    if (f.scalars != r.scalars)
        return "scalar columns " + list(f.scalars) + " in the file, " + list(r.scalars) +
               " in this version of tribomc: finish the file with the version that made it";
    if (f.series != r.series || f.series_tau != r.series_tau) return "other series or output times";
    if (f.events != r.events) return f.events ? "the file stores events, this run does not" : "this run stores events, the file does not";
    if (f.timeline != r.timeline)
        return fmt::format("{} timeline windows in the file, {} here (classify.timeline; 0: no motion datasets)", f.timeline,
                           r.timeline);
    return "";
}

void print_progress(std::int64_t done, std::int64_t total, std::int64_t failed, double elapsed) {
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : NAN;
    std::fprintf(stderr, "tribomc run: %lld/%lld samples (%.1f%%), %.4g/s, ETA %s, failed %lld\n",
                 static_cast<long long>(done), static_cast<long long>(total),
                 total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0, rate,
                 std::isfinite(eta) ? (std::to_string(static_cast<long long>(std::ceil(eta))) + " s").c_str() : "?",
                 static_cast<long long>(failed));
}

/// The part of `todo` inside [lo, hi) (one target batch).
IntervalSet restrict_to(const IntervalSet& todo, std::int64_t lo, std::int64_t hi) {
    IntervalSet r;
    for (const Chunk& c : todo.intervals()) {
        const std::int64_t b = std::max(c.begin, lo), e = std::min(c.end, hi);
        if (b < e) r.append(b, e);
    }
    return r;
}

/// Device and inode of a path (both 0 when it does not exist).
struct FileIdentity {
    dev_t dev = 0;
    ino_t ino = 0;
    int error = 0;  // errno of stat()
    bool same(const FileIdentity& o) const { return dev == o.dev && ino == o.ino; }
};
FileIdentity file_identity(const std::string& path) {
    struct stat st {};
    FileIdentity id;
    if (::stat(path.c_str(), &st) == 0) {
        id.dev = st.st_dev;
        id.ino = st.st_ino;
    } else {
        id.error = errno;
    }
    return id;
}

/// Rank 0, between blocks: the path must still name the file the ranks write. When the folder was
/// removed or the file replaced, the rows go to a file nobody can open any more: stop the whole
/// run now (every rank, MPI_Abort), with one message naming the file and the cause, rather than
/// computing for hours into the void. Nothing is created again in its place.
void check_output_still_there(MPI_Comm comm, const std::string& out, const FileIdentity& id) {
    const FileIdentity now = file_identity(out);
    if (now.same(id)) return;
    const std::string why = now.error != 0 ? std::string(std::strerror(now.error)) + ": its folder was removed or renamed"
                                           : "the path now names another file";
    std::fprintf(stderr, "error: tribomc run: the result file %s vanished during the run (%s); stopping, no result\n",
                 out.c_str(), why.c_str());
    std::fflush(stderr);
    MPI_Abort(comm, 1);
}

struct TargetMeasure {
    double width = 0;
    std::int64_t failed = 0;  // failed rows among the measured ones
};

/// Rank 0, after a batch (every rank's rows synced): the target's width over rows [0, rows).
/// The same statistics /summary and /sensitivity report: the mean's CI over the rows that count
/// for the summary, the Wilson interval of a class probability (failed rows count, as in
/// /summary/orbit), or the widest ST CI of the saltelli rows (failed rows NaN).
TargetMeasure measure_target_width(const ParallelFile& pf, const Layout& L, const Sampler& sampler,
                                   const io::Scene& scene, std::int64_t rows) {
    const uq::TargetSpec& t = scene.target;
    const std::size_t n = static_cast<std::size_t>(rows);
    std::vector<std::int8_t> status(n), orbit(n);
    std::vector<double> y(n, NAN);
    int column = -1;
    for (std::size_t c = 0; c < L.scalars.size(); ++c)
        if (L.scalars[c] == t.output) column = static_cast<int>(c);
    solver::OrbitClass cls{};
    const bool is_class = t.output.rfind("orbit:", 0) == 0 && solver::parse_orbit_class(t.output.substr(6), cls);
    if (column < 0 && !is_class)
        throw ConfigError("design.target.output", t.output, "a scalar output of this scene or orbit:CLASS",
                          "not an output of this scene");
    for (std::int64_t r = 0; r < rows; r += kReadBlock) {
        const std::int64_t m = std::min(kReadBlock, rows - r);
        pf.read_status(r, m, status.data() + r);
        pf.read_orbit(r, m, orbit.data() + r);
        if (column >= 0) pf.read_scalar(column, r, m, y.data() + r);
    }
    TargetMeasure out;
    out.failed = std::count(status.begin(), status.end(), std::int8_t{1});
    y = output_values(t.output, status, orbit, std::move(y));
    if (t.st_width > 0) {
        uq::SobolOptions so;
        so.bootstrap = scene.sensitivity.bootstrap;
        so.level = scene.sensitivity.level;
        so.seed = scene.design.seed;
        out.width = st_ci_width(y, static_cast<int>(L.d()), so);
        return out;
    }
    if (is_class) {
        std::int64_t in = 0, total = 0;
        for (std::size_t i = 0; i < n; ++i) {
            if (status[i] < 0 || !sampler.counts_for_summary(static_cast<std::int64_t>(i))) continue;
            ++total;
            if (status[i] == 0 && y[i] == 1.0) ++in;
        }
        out.width = class_ci_halfwidth(in, total, scene.sensitivity.level);
        return out;
    }
    uq::Moments mom;
    for (std::size_t i = 0; i < n; ++i)
        if (status[i] == 0 && sampler.counts_for_summary(static_cast<std::int64_t>(i))) mom.add(y[i]);
    out.width = mean_ci_halfwidth(mom, scene.sensitivity.level);
    return out;
}

/// Ranks of `comm` on this rank's node (shared memory), for the default --max-memory.
int ranks_on_node(MPI_Comm comm) {
    MPI_Comm node = MPI_COMM_NULL;
    MPI_Comm_split_type(comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
    int n = 1;
    MPI_Comm_size(node, &n);
    MPI_Comm_free(&node);
    return n;
}

/// Bytes a result file and its event staging files take now (a --resume needs only the rest).
std::int64_t bytes_on_disk(const std::string& out) {
    std::error_code ec;
    std::int64_t b = static_cast<std::int64_t>(std::filesystem::file_size(out, ec));
    if (ec) b = 0;
    for (const auto& e : std::filesystem::directory_iterator(events_staging_dir(out), ec))
        if (e.is_regular_file(ec)) b += static_cast<std::int64_t>(e.file_size(ec));
    return b;
}

/// Rank 0, before anything is written (issue 19, preflight.hpp): the estimate, with a pilot only
/// when event logs are stored (every other size follows from the layout), the memory plan, and
/// the disk check unless --allow-large. Throws ConfigError when the run would not fit.
Preflight preflight_run(const io::Scene& scene, const Layout& L, const RunOptions& o, const std::string& out, int ranks,
                        int node_ranks, std::int64_t on_disk) {
    std::optional<Pilot> pilot;
    if (L.events) pilot = run_pilot(scene, PilotOptions{});
    PreflightOptions po;
    po.out = out;
    po.ranks = ranks;
    po.ranks_on_node = node_ranks;
    po.max_memory = o.max_memory;
    po.max_output = o.max_output;
    po.max_chunk = o.chunks.max_chunk;
    Preflight p = preflight(scene, L, pilot ? &*pilot : nullptr, po);
    if (!o.allow_large) check_disk(p, on_disk);
    const std::int64_t limit = o.max_memory > 0 ? o.max_memory : default_max_memory(node_ranks);
    p.memory = plan_memory(scene, L, pilot ? &*pilot : nullptr, limit, o.chunks.max_chunk);
    return p;
}

/// True when an error message names a full disk or a file-size or quota limit.
bool out_of_space(const std::string& what) {
    for (int e : {ENOSPC, EFBIG, EDQUOT})
        if (what.find(std::strerror(e)) != std::string::npos) return true;
    return false;
}

/// A write that fails while the rows are computed (a full disk) cannot be unwound: the other ranks
/// are inside the scheduler or the file's collective close, so leaving through destructors would
/// hang them. The failing rank says why and ends the job (MPI_Abort, exit 1), as a kill would; the
/// rows written so far are intact and --resume computes the rest (a torn event record included).
[[noreturn]] void abort_rows(MPI_Comm comm, const std::string& what, std::int64_t peak_bytes, const std::string& out) {
    std::string msg = what;
    if (out_of_space(what))
        msg += fmt::format(": not enough space for {}: the run needs {} at its peak (pre-flight estimate), {} are free: "
                           "free space and run again with --resume (finished rows are kept)",
                           out, format_bytes(static_cast<double>(peak_bytes)),
                           format_bytes(static_cast<double>(free_space(out))));
    const int rank = rank_of(comm);
    if (rank == 0) std::fprintf(stderr, "error: %s\n", msg.c_str());
    else std::fprintf(stderr, "error (rank %d): %s\n", rank, msg.c_str());
    std::fflush(stderr);
    MPI_Abort(comm, 1);
    std::abort();  // MPI_Abort does not return
}

/// Stage a sample's event log (sample < 0: flush), or end the job saying why (abort_rows).
void stage_or_abort(MPI_Comm comm, EventStager& st, std::int64_t sample, const std::vector<solver::Event>& events,
                    std::int64_t peak_bytes, const std::string& out) {
    try {
        if (sample >= 0) st.add(sample, events);
        else st.flush();
    } catch (const std::exception& e) {
        abort_rows(comm, std::string("writing the event logs: ") + e.what(), peak_bytes, out);
    }
}

/// Write a block of rows, or end the job saying why (abort_rows).
void write_or_abort(MPI_Comm comm, ParallelFile& pf, const RowBlock& b, std::int64_t peak_bytes, const std::string& out) {
    try {
        pf.write(b);
    } catch (const std::exception& e) {
        abort_rows(comm, e.what(), peak_bytes, out);
    }
}

/// Bytes the final serial phase may add to the file (preflight.hpp finish_reserve_bytes): the
/// staged event logs as they are, and the post-pass entries' payload.
std::int64_t finish_bytes_estimate(const std::string& out, const Layout& L, const std::vector<SummaryEntry>& post,
                                   bool stage_events) {
    std::int64_t staged = 0, data = 0;
    if (stage_events) {
        std::error_code ec;
        for (const auto& e : std::filesystem::directory_iterator(events_staging_dir(out), ec))
            if (e.is_regular_file(ec)) staged += static_cast<std::int64_t>(e.file_size(ec));
    }
    for (const SummaryEntry& e : post) {
        data += 8 * static_cast<std::int64_t>(e.d.size() + e.i.size());
        for (const auto& x : e.s) data += 64 + static_cast<std::int64_t>(x.size());
    }
    return finish_reserve_bytes(L, staged, static_cast<std::int64_t>(post.size()), data);
}

/// Reserve `bytes` past the end of `path` (the copy of `out` being finished) before the final
/// phase writes anything, so that a full
/// disk (or a file-size limit) stops the run while the file is still exactly the rows phase's
/// file — complete = 0, every row in place — which `--resume` finishes once space is free.
/// HDF5 allocates at its end-of-address, below the reserved end of file, and truncates the file
/// to what it used when it closes it. Throws with the file, the size and the cause.
void reserve_for_finish(const std::string& path, const std::string& out, std::int64_t bytes) {
    const int fd = ::open(path.c_str(), O_WRONLY);
    if (fd < 0) throw std::runtime_error(fmt::format("cannot open {} to finish it: {}", out, std::strerror(errno)));
    struct stat st {};
    const off_t size = ::fstat(fd, &st) == 0 ? st.st_size : 0;
    const int rc = ::posix_fallocate(fd, size, static_cast<off_t>(bytes));
    if (rc != 0 && rc != EOPNOTSUPP && rc != ENOSYS && rc != EINVAL) {
        (void)::ftruncate(fd, size);  // give back whatever was allocated; the rows stay untouched
        ::close(fd);
        throw std::runtime_error(fmt::format(
            "not enough space to finish {}: reserving {:.3g} MB for /samples/reason, /events and /summary failed ({}); "
            "the final phase needs {} more, {} are free: every row is in the file (complete = 0): free space and run "
            "again with --resume",
            out, static_cast<double>(bytes) / 1e6, std::strerror(rc), format_bytes(static_cast<double>(bytes)),
            format_bytes(static_cast<double>(free_space(path)))));
    }
    ::close(fd);
}

/// The copy of OUT that the final phase completes and then renames over OUT.
std::string finishing_path(const std::string& out) { return out + ".finishing"; }

/// Rank 0, serial, after every rank closed the parallel file: reasons, /summary, attributes.
void finish_file(const std::string& path, const std::string& out, const Layout& L, const Accumulators& acc,
                 const std::vector<SummaryEntry>& post, bool test_model, double level, int n_ranks,
                 double wall_this_run, bool stage_events, RunReport& rep, const io::Scene& scene) {
    io::Handle f = io::open_file(path, true);
    // /events from the staging files (a complete file resumed keeps the /events it has).
    if (stage_events) {
        const double t0 = MPI_Wtime();
        const StagedIndex idx = scan_staging(events_staging_dir(out), L.n);
        const EventsWritten w = assemble_events(f, idx, L.events_cap);
        rep.events_stored = w.events;
        rep.events_dropped = w.dropped;
        rep.events_seconds = MPI_Wtime() - t0;
    } else if (L.events) {
        io::Handle g = io::open_group(f, "events");
        rep.events_stored = io::read_attr_int(g, "n_events");
        rep.events_dropped = io::read_attr_int(g, "n_dropped");
    }
    // /samples/reason (vlen) from the staging column, in blocks.
    {
        io::Handle staged = io::open_dataset(f, "run/reason_text");
        io::Handle reason = io::open_dataset(f, "samples/reason");
        io::Handle ft = io::fixed_string_type(kReasonLength);
        io::Handle vt = io::vlen_string_type();
        std::vector<char> buf(static_cast<std::size_t>(kReadBlock) * kReasonLength);
        std::vector<const char*> ptr;
        for (std::int64_t r = 0; r < L.n; r += kReadBlock) {
            const std::int64_t n = std::min(kReadBlock, L.n - r);
            io::read_rows(staged, ft, r, n, buf.data());
            // Fixed strings are NUL-padded but may fill all kReasonLength bytes: terminate copies.
            std::vector<std::string> s(static_cast<std::size_t>(n));
            ptr.assign(static_cast<std::size_t>(n), nullptr);
            for (std::int64_t j = 0; j < n; ++j) {
                const char* p = buf.data() + static_cast<std::size_t>(j) * kReasonLength;
                s[static_cast<std::size_t>(j)].assign(p, strnlen(p, kReasonLength));
                ptr[static_cast<std::size_t>(j)] = s[static_cast<std::size_t>(j)].c_str();
            }
            io::write_rows(reason, vt, r, n, ptr.data());
        }
    }
    // Test hook (TRIBOMC_TEST_PAUSE_FINISH=SECONDS): pause in the middle of the final phase, with
    // the copy half finished, so that a test can kill the run there (tests/ensemble/kill_phases.sh).
    if (const char* pause = std::getenv("TRIBOMC_TEST_PAUSE_FINISH")) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(pause)));
    }
    io::unlink(f, "summary");
    io::unlink(f, "run/accuracy");
    std::vector<SummaryEntry> e;
    auto scalar = [&](const std::string& p, double v) { e.push_back(SummaryEntry::doubles(p, {v}, {0})); };
    auto vec = [&](const std::string& p, std::vector<double> d, std::vector<hsize_t> shape = {}) {
        e.push_back(SummaryEntry::doubles(p, std::move(d), std::move(shape)));
    };
    auto iscalar = [&](const std::string& p, std::int64_t v) { e.push_back(SummaryEntry::ints(p, {v}, {0})); };
    for (std::size_t c = 0; c < L.scalars.size(); ++c) {
        const uq::Moments& m = acc.all[c];
        const std::string base = "summary/" + L.scalars[c] + "/";
        scalar(base + "mean", m.count > 0 ? m.mean : NAN);
        scalar(base + "std", m.stddev());
        // With independent replicates the post-pass writes mean_ci from them (postpass.hpp).
        if (scene.design.replicates <= 1) {
            const uq::Interval ci = uq::mean_ci(m, level);
            vec(base + "mean_ci", {ci.lo, ci.hi});
        }
        iscalar(base + "n_valid", static_cast<std::int64_t>(m.count));
    }
    if (!test_model) {
        std::vector<std::string> names;
        std::vector<double> prob, pci;
        for (int k = 0; k < kClasses; ++k) {
            names.emplace_back(solver::to_string(static_cast<solver::OrbitClass>(k)));
            prob.push_back(acc.classes.probability(k));
            const uq::Interval ci = acc.classes.probability_ci(k, level);
            pci.push_back(ci.lo);
            pci.push_back(ci.hi);
        }
        io::write_strings(f, "summary/orbit/classes", names);
        e.push_back(SummaryEntry::ints("summary/orbit/counts", acc.classes.counts));
        vec("summary/orbit/probability", prob);
        vec("summary/orbit/probability_ci", pci, {static_cast<hsize_t>(kClasses), 2});
        for (int k = 0; k < kClasses; ++k) {
            if (k == static_cast<int>(solver::OrbitClass::failed) || acc.classes.counts[static_cast<std::size_t>(k)] == 0)
                continue;
            for (std::size_t c = 0; c < L.scalars.size(); ++c) {
                const uq::Moments& m = acc.conditional(k, static_cast<int>(c));
                const std::string base = std::string("summary/conditional/") +
                                         solver::to_string(static_cast<solver::OrbitClass>(k)) + "/" +
                                         L.scalars[c] + "/";
                scalar(base + "mean", m.count > 0 ? m.mean : NAN);
                scalar(base + "std", m.stddev());
                iscalar(base + "n", static_cast<std::int64_t>(m.count));
            }
        }
    }
    write_entries(f, e);
    for (const SummaryEntry& p : post)
        if (p.path.rfind("convergence/", 0) == 0) {
            io::unlink(f, "convergence");  // a resumed target run measures its batches again
            break;
        }
    write_entries(f, post);
    // The post-pass ran before /events existed: a bifurcation diagram (a one-input grid) is redone
    // from the file, now with the settled impact speeds from /events (sensitivity_pass.hpp).
    if (L.events) {
        const std::vector<SummaryEntry> bif = bifurcation_entries(f);
        if (!bif.empty()) {
            io::unlink(f, "bifurcation");
            write_entries(f, bif);
        }
    }
    const double previous = io::read_attr_double(f, "wall_seconds");
    io::write_attr(f, "wall_seconds", previous + wall_this_run);
    io::write_attr(f, "n_ranks", static_cast<std::int64_t>(n_ranks));
    // A scene in physical units (issue 7): the scales as root attributes with units, and the
    // mapped parameters of every row in /inputs_dimensionless (no-ops otherwise).
    io::write_scales_h5(f, scene);
    io::write_inputs_dimensionless_h5(f, scene);
    describe_datasets(f);  // units and description on every dataset (dataset_docs.hpp)
    io::check(H5Fflush(f, H5F_SCOPE_GLOBAL), "H5Fflush");
    // Last: the file is complete only once every sample has a row and the post-pass is stored.
    io::write_attr(f, "complete", std::int64_t{1});
}

}  // namespace

namespace {
/// CPU seconds of the calling thread: a sample's cost without the time other processes took the
/// core (the pilot's samples on a busy machine; a run's ranks each have a core).
double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
}  // namespace

Layout scene_layout(const io::Scene& scene, std::int64_t events_cap) {
    const Sampler sampler(run_scene(scene));
    const Evaluator eval(scene, sampler.names());
    return make_layout(scene, sampler, eval, events_cap);
}

Pilot run_pilot(const io::Scene& scene, const PilotOptions& o) {
    const Sampler sampler(run_scene(scene));
    Evaluator eval(scene, sampler.names());
    const Layout L = make_layout(scene, sampler, eval, 0);
    Pilot p;
    p.class_counts.assign(kClasses, 0);
    p.values.assign(L.scalars.size(), {});
    const std::int64_t N = sampler.rows(), M = std::clamp<std::int64_t>(o.samples, 1, std::max<std::int64_t>(N, 1));
    RowBlock b;
    double reasons = 0;
    const double horizon = scene.problem.solver.horizon, window = scene.problem.classify.window;
    const double t_settled = horizon - (window > 0 ? window : 0.3 * horizon);  // as the bifurcation diagram
    const double t0 = steady_seconds();
    for (std::int64_t k = 0; k < M && N > 0; ++k) {
        if (k > 0 && o.max_seconds > 0 && steady_seconds() - t0 > o.max_seconds) break;
        const std::int64_t i = (2 * k + 1) * N / (2 * M);  // spread evenly over the design
        b.reset(L, i, 1);
        sampler.row(i, b.inputs.data());
        // The process's first solve pays one-time costs (first-touch page faults, lazy binding):
        // 3x a later one's CPU time (default.toml). Warm up on the first row, uncounted.
        if (k == 0) eval(b.inputs.data(), b, 0, -1);
        const double cpu0 = thread_cpu_seconds();
        const bool failed = eval(b.inputs.data(), b, 0, -1);  // rank -1: no test hook
        ++p.samples;
        p.seconds.push_back(thread_cpu_seconds() - cpu0);
        if (failed) {
            ++p.failed;
            reasons += static_cast<double>(strnlen(b.reason.data(), kReasonLength));
        } else {
            const int cls = b.orbit[0];
            if (cls >= 0 && cls < kClasses) ++p.class_counts[static_cast<std::size_t>(cls)];
            for (std::size_t c = 0; c < L.scalars.size(); ++c) p.values[c].push_back(b.scalars[c][0]);
        }
        if (!L.events) continue;
        p.events.push_back(static_cast<std::int64_t>(eval.events().size()));
        std::int64_t settled = 0;
        for (const solver::Event& e : eval.events())
            settled += e.kind == solver::EventKind::Impact && e.tau >= t_settled && std::isfinite(e.v_before);
        p.settled_impacts.push_back(std::min<std::int64_t>(settled, kBifurcationMaxImpacts));
    }
    p.wall_seconds = steady_seconds() - t0;
    p.reason_bytes = p.failed > 0 ? reasons / static_cast<double>(p.failed) : 0.0;
    return p;
}

RunReport run_ensemble(MPI_Comm comm, const RunOptions& o) {
    const double t_start = MPI_Wtime();
    const int rank = rank_of(comm), size = size_of(comm);
    RunReport rep;

    // 1. The scene: rank 0 reads the text, every rank parses it (deterministic: all ranks agree,
    //    or all throw the same ConfigError).
    //    The scene may be a result file's own (`run FILE.h5 --resume`, scene_source.hpp).
    SetupError err;
    SceneSource src;
    if (rank == 0) {
        try {
            src = scene_source(o);
        } catch (const ConfigError& e) {
            err.capture(e);
        }
    }
    err.share(comm);
    bcast_string(comm, src.text);
    bcast_string(comm, src.origin);
    bcast_string(comm, src.out);
    MPI_Bcast(&src.events_cap, 1, MPI_INT64_T, 0, comm);
    const io::Scene scene = io::parse_scene(src.text, src.origin, o.sets);
    // A stop-on-target run ([design.target], target.hpp) allocates the rows of its whole budget and
    // computes them batch by batch; without a target the plan is one batch of design.samples.
    const TargetPlan plan = plan_target(scene);
    const Sampler sampler(run_scene(scene));
    Evaluator eval(scene, sampler.names());
    const bool test_model = scene.problem.params.kind != model::ModelKind::Bush;

    // A result file as the scene: its own event cap unless --events-cap says otherwise.
    Layout L =
        make_layout(scene, sampler, eval, o.events_cap_given || src.events_cap < 0 ? o.events_cap : src.events_cap);
    FileMeta meta;
    meta.scene = scene.text;
    meta.seed = static_cast<std::int64_t>(scene.design.seed);
    meta.design = sampler.design_name();
    meta.n_ranks = size;
    meta.design_rows = &sampler.design();
    rep.out = src.out;
    rep.n_samples = L.n;

    // 2. The file (rank 0): create it, or check and scan it for --resume.
    IntervalSet todo;
    std::int64_t resumed = 0;
    int run_id = 0;  // this run's number on the file's event staging directory
    // Events are staged and assembled unless the file is complete with /events already assembled
    // (a --resume of a finished file computes nothing and keeps them).
    int stage_events = L.events ? 1 : 0;
    int complete_before = 0;  // --resume of a file that is already complete
    FileIdentity out_identity;  // rank 0: the result file's device and inode, checked while rows run
    // Pre-flight (rank 0, broadcast): rows buffered per write, the post-pass's series block, and
    // the disk the run needs at its peak (for the messages of a run that runs out of space).
    Preflight pre;
    const int node_ranks = ranks_on_node(comm);
    if (rank == 0) {
        try {
            namespace fs = std::filesystem;
            // The folder must exist and be a writable folder (a clear error once, not an HDF5
            // failure on every rank).
            {
                const fs::path parent = fs::path(rep.out).parent_path().empty() ? fs::path(".") : fs::path(rep.out).parent_path();
                std::error_code ec;
                const fs::file_status ps = fs::status(parent, ec);
                if (!fs::exists(ps))
                    throw ConfigError("--out", rep.out, "a path in an existing folder", "folder " + parent.string() + " does not exist");
                if (!fs::is_directory(ps))
                    throw ConfigError("--out", rep.out, "a path in an existing folder", parent.string() + " is not a folder");
                if (::access(parent.c_str(), W_OK | X_OK) != 0)
                    throw ConfigError("--out", rep.out, "a path in a folder you can write to",
                                      "folder " + parent.string() + ": " + std::strerror(errno));
            }
            const bool exists = fs::exists(rep.out);
            if (exists && !o.resume && !o.force)
                throw ConfigError("--out", rep.out,
                                  "a path that does not exist yet, or --resume to continue the file, or --force to replace it",
                                  "file exists");
            // --force replaces a result file, never anything else (a typo must not delete a scene).
            if (exists && o.force && fs::is_directory(rep.out))
                throw ConfigError("--out", rep.out, "an HDF5 result file to replace with --force", "a directory");
            if (exists && o.force && !io::is_hdf5(rep.out))
                throw ConfigError("--out", rep.out, "an HDF5 result file to replace with --force",
                                  "not an HDF5 file, not replaced");
            // Nothing is written when the run would not fit on the disk or in --max-memory (the
            // bytes of a file --resume continues or --force replaces count as available).
            pre = preflight_run(scene, L, o, rep.out, size, node_ranks, exists ? bytes_on_disk(rep.out) : 0);
            if (exists && o.resume) {
                if (!io::is_hdf5(rep.out))
                    throw ConfigError("--out", rep.out, "a result file of tribomc run", "not an HDF5 file");
                // A file HDF5 cannot read (truncated, damaged) is bad input to --resume, like one
                // from another scene: exit 2 with HDF5's cause, and the file is left as it is.
                try {
                    io::Handle f = io::open_file(rep.out, L.events);
                    if (!io::has_attr(f, "scene") || !io::has_attr(f, "seed") || !io::exists(f, "run/scalars"))
                        throw ConfigError("--out", rep.out, "a result file of tribomc run", "no scene attribute");
                    const FileInfo info = read_file_info(f);
                    complete_before = info.complete ? 1 : 0;
                    if (info.meta.scene != meta.scene) throw scene_mismatch(rep.out, info.meta.scene, meta.scene);
                    if (info.meta.seed != meta.seed)
                        throw ConfigError("--resume", rep.out, "a file made with the same design.seed",
                                          "seed " + std::to_string(info.meta.seed) + " in the file");
                    const Layout FL = read_layout(f);
                    // Nothing to retype: without --events-cap a resumed run stores events as the file does.
                    if (L.events && FL.events && !o.events_cap_given) L.events_cap = FL.events_cap;
                    if (const std::string why = layout_difference(FL, L); !why.empty())
                        throw ConfigError("--resume", rep.out, "a file with this scene's inputs and outputs",
                                          "different datasets: " + why);
                    if (L.events && FL.events_cap != L.events_cap)
                        throw ConfigError("--events-cap", std::to_string(L.events_cap),
                                          "the cap the file was started with, " + std::to_string(FL.events_cap),
                                          "a resumed run must store events the same way");
                    io::Handle st = io::open_dataset(f, "samples/status");
                    if (L.events && info.complete && io::exists(f, "events/offsets")) {
                        stage_events = 0;
                        fs::remove_all(events_staging_dir(rep.out));  // left by a kill right after completion
                    }
                    if (stage_events) {
                        // A row counts as done only with its event log staged: rows whose record is
                        // torn or lost are reset to "not yet run" and computed again.
                        const StagedIndex idx = scan_staging(events_staging_dir(rep.out), L.n);
                        std::vector<std::int8_t> sb(static_cast<std::size_t>(std::min(kReadBlock, std::max<std::int64_t>(L.n, 1))));
                        std::int64_t reset = 0;
                        for (std::int64_t r = 0; r < L.n; r += kReadBlock) {
                            const std::int64_t n = std::min(kReadBlock, L.n - r);
                            io::read_rows(st, H5T_NATIVE_INT8, r, n, sb.data());
                            const auto miss = missing_event_rows(idx, sb.data(), r, n);
                            if (miss.empty()) continue;
                            for (std::int64_t i : miss) sb[static_cast<std::size_t>(i - r)] = -1;
                            io::write_rows(st, H5T_NATIVE_INT8, r, n, sb.data());
                            reset += static_cast<std::int64_t>(miss.size());
                        }
                        if (reset > 0) {
                            io::check(H5Fflush(f, H5F_SCOPE_GLOBAL), "H5Fflush");
                            if (!o.quiet)
                                std::fprintf(stderr, "tribomc run: %lld finished row%s without a staged event log (%lld torn bytes): computing %s again\n",
                                             static_cast<long long>(reset), reset == 1 ? "" : "s",
                                             static_cast<long long>(idx.torn_bytes), reset == 1 ? "it" : "them");
                        }
                    }
                    std::vector<std::int8_t> buf(static_cast<std::size_t>(std::min(kReadBlock, std::max<std::int64_t>(L.n, 1))));
                    for (std::int64_t r = 0; r < L.n; r += kReadBlock) {
                        const std::int64_t n = std::min(kReadBlock, L.n - r);
                        io::read_rows(st, H5T_NATIVE_INT8, r, n, buf.data());
                        todo.append(IntervalSet::pending(buf.data(), n, r));
                    }
                    resumed = L.n - todo.count();
                } catch (const io::H5Error& e) {
                    throw ConfigError("--resume", rep.out, "a readable result file of tribomc run",
                                      std::string("cannot be read: ") + e.what());
                }
            } else {
                if (src.from_partial && !o.quiet)
                    std::fprintf(stderr, "tribomc run: %s was killed while being created: starting it again from the scene "
                                         "stored in %s.tmp\n", rep.out.c_str(), rep.out.c_str());
                if (exists) fs::remove(rep.out);
                // Staging files (and a half-finished copy) of an earlier file of this name belong
                // to no file now.
                fs::remove_all(events_staging_dir(rep.out));
                fs::remove(finishing_path(rep.out));
                try {
                    create_result_file(rep.out, L, meta);
                } catch (const io::H5Error& e) {
                    if (!out_of_space(e.what())) throw;
                    throw std::runtime_error(fmt::format(
                        "{}: the result file needs {} as created and the run {} at its peak, {} are free on its filesystem: "
                        "free space and run again",
                        e.what(), format_bytes(static_cast<double>(pre.created_bytes)),
                        format_bytes(static_cast<double>(pre.peak_disk_bytes)),
                        format_bytes(static_cast<double>(free_space(rep.out)))));
                }
                todo = IntervalSet::range(L.n);
            }
            out_identity = file_identity(rep.out);
            if (stage_events) {
                fs::create_directories(events_staging_dir(rep.out));
                run_id = next_run_id(events_staging_dir(rep.out));
            }
        } catch (const ConfigError& e) {
            err.capture(e);
        } catch (const std::exception& e) {
            err.capture(e);
        }
    }
    err.share(comm);
    {
        std::int64_t plan_numbers[3] = {pre.memory.buffer_rows, pre.memory.postpass_block_bytes, pre.peak_disk_bytes};
        MPI_Bcast(plan_numbers, 3, MPI_INT64_T, 0, comm);
        pre.memory.buffer_rows = plan_numbers[0];
        pre.memory.postpass_block_bytes = plan_numbers[1];
        pre.peak_disk_bytes = plan_numbers[2];
    }
    MPI_Bcast(&resumed, 1, MPI_INT64_T, 0, comm);
    MPI_Bcast(&run_id, 1, MPI_INT, 0, comm);
    MPI_Bcast(&stage_events, 1, MPI_INT, 0, comm);
    MPI_Bcast(&complete_before, 1, MPI_INT, 0, comm);
    MPI_Bcast(&L.events_cap, 1, MPI_INT64_T, 0, comm);
    rep.resumed = resumed;
    // A complete target run resumed: its unneeded batches stay "not yet run" (status −1) and its
    // /convergence history is kept as it is.
    if (plan.enabled && complete_before) todo = IntervalSet();
    const bool measure_target = plan.enabled && !complete_before;
    std::int64_t to_do = L.n - resumed;  // rows computed now (a target run may stop before its budget)
    MPI_Bcast(&to_do, 1, MPI_INT64_T, 0, comm);
    if (plan.enabled && complete_before) to_do = 0;
    std::optional<TargetMonitor> monitor;
    if (measure_target) monitor.emplace(scene.target, plan);

    // 3. Rows, on every rank.
    Accumulators acc(static_cast<int>(L.scalars.size()), kClasses);
    const int nS = static_cast<int>(L.scalars.size());
    double compute_seconds = 0, io_seconds = 0, comm_seconds = 0;
    std::int64_t staged_bytes = 0;  // event staging bytes this rank wrote
    std::int64_t failed_rows = 0;  // every failed row (also those that do not count for /summary)
    SchedulerStats sstats;
    {
        ParallelFile pf(comm, rep.out);
        if (resumed > 0) {
            // Rows done before: each rank adds a slice to its accumulators, before any new row
            // is written (the barrier), so none is counted twice.
            const std::int64_t lo = L.n * rank / size, hi = L.n * (rank + 1) / size;
            std::vector<std::int8_t> st(static_cast<std::size_t>(kReadBlock)), ob(st.size());
            std::vector<double> v(st.size() * static_cast<std::size_t>(nS)), row(static_cast<std::size_t>(nS));
            for (std::int64_t r = lo; r < hi; r += kReadBlock) {
                const std::int64_t n = std::min(kReadBlock, hi - r);
                pf.read_status(r, n, st.data());
                pf.read_orbit(r, n, ob.data());
                for (int c = 0; c < nS; ++c) pf.read_scalar(c, r, n, v.data() + static_cast<std::size_t>(c) * kReadBlock);
                for (std::int64_t j = 0; j < n; ++j) {
                    if (st[static_cast<std::size_t>(j)] == 1) ++failed_rows;
                    if (!sampler.counts_for_summary(r + j)) continue;
                    for (int c = 0; c < nS; ++c) row[static_cast<std::size_t>(c)] = v[static_cast<std::size_t>(c * kReadBlock + j)];
                    acc.add(st[static_cast<std::size_t>(j)], ob[static_cast<std::size_t>(j)], row.data());
                }
            }
        }
        MPI_Barrier(comm);

        // Event logs: this rank's staging file (created by every rank before the first chunk;
        // a failure here is collective, so no rank is left waiting for chunks).
        std::unique_ptr<EventStager> stager;
        if (stage_events) {
            SetupError serr;
            try {
                stager = std::make_unique<EventStager>(events_staging_dir(rep.out), run_id, rank, L.events_cap);
            } catch (const std::exception& e) {
                serr.capture(e);
            }
            int bad = serr.kind, any = 0;
            MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, comm);
            if (any) throw std::runtime_error(serr.kind ? serr.detail : "event staging failed on another rank");
        }

        const double t_rows = steady_seconds();
        // Rows are buffered per chunk (at most `cap` rows: 8 MB, or less to stay within
        // --max-memory, preflight.hpp plan_memory) and written when the buffer is full or the
        // chunk ends: a handful of independent writes per chunk.
        const std::int64_t cap = pre.memory.buffer_rows;
        RowBlock block;
        std::vector<double> x(static_cast<std::size_t>(std::max<std::int64_t>(L.d(), 1)));
        std::vector<double> vals(static_cast<std::size_t>(nS));
        std::int64_t computed = 0, failed_earlier = 0;  // rank 0: rows of earlier batches, this run
        double last_identity_check = steady_seconds();
        // One scheduler per batch: the batch's rows are handed out, every rank finishes, and (with
        // a target) rank 0 measures the width from the file before the next batch is allowed.
        for (std::size_t bi = 0; bi < plan.batches.size(); ++bi) {
            const IntervalSet batch =
                plan.enabled ? restrict_to(todo, bi == 0 ? 0 : plan.rows(bi - 1), plan.rows(bi)) : todo;
            Scheduler sched(comm, batch, o.chunks);
            if (rank == 0 && !o.quiet) {
                const std::int64_t before = computed, total = computed + batch.count(), failed0 = failed_earlier;
                sched.on_progress(
                    [&, before, total, failed0](std::int64_t done, std::int64_t failed) {
                        print_progress(before + done, total, failed0 + failed, steady_seconds() - t_rows);
                    },
                    o.progress_interval);
            }
            std::int64_t done_since = 0, failed_since = 0;
            double seconds_since = 0;
            for (Chunk c = sched.next(); !c.empty(); c = sched.next(done_since, failed_since, seconds_since)) {
                done_since = failed_since = 0;
                seconds_since = 0;
                // A block is written when it is full (cap rows) or has been open for flush_seconds,
                // so a kill loses little work however slow the samples are.
                for (std::int64_t b0 = c.begin; b0 < c.end; b0 += block.count) {
                    block.reset(L, b0, std::min(cap, c.end - b0));
                    const std::int64_t n = std::min(cap, c.end - b0);
                    const double tc = MPI_Wtime();
                    for (std::int64_t j = 0; j < n; ++j) {
                        sampler.row(b0 + j, block.inputs.data() + j * L.d());
                        const bool failed = eval(block.inputs.data() + j * L.d(), block, j, rank);
                        if (stager) stage_or_abort(comm, *stager, b0 + j, eval.events(), pre.peak_disk_bytes, rep.out);
                        block.count = j + 1;
                        if (failed) ++failed_rows;
                        if (sampler.counts_for_summary(b0 + j)) {
                            for (int s = 0; s < nS; ++s)
                                vals[static_cast<std::size_t>(s)] = block.scalars[static_cast<std::size_t>(s)][static_cast<std::size_t>(j)];
                            acc.add(block.status[static_cast<std::size_t>(j)], block.orbit[static_cast<std::size_t>(j)], vals.data());
                        }
                        if (rank == 0) sched.add_local_progress(1, failed ? 1 : 0);
                        if (MPI_Wtime() - tc > kFlushSeconds) break;
                    }
                    // Workers report per chunk (rank 0 counted its samples one by one above).
                    done_since += block.count;
                    failed_since += std::count(block.status.begin(), block.status.begin() + block.count, std::int8_t{1});
                    compute_seconds += MPI_Wtime() - tc;
                    seconds_since += MPI_Wtime() - tc;
                    // The block's event logs reach the kernel before its rows' status does.
                    if (stager) stage_or_abort(comm, *stager, -1, {}, pre.peak_disk_bytes, rep.out);
                    write_or_abort(comm, pf, block, pre.peak_disk_bytes, rep.out);
                    if (rank == 0 && steady_seconds() - last_identity_check > 1.0) {
                        check_output_still_there(comm, rep.out, out_identity);
                        last_identity_check = steady_seconds();
                    }
                }
            }
            sched.finish();
            const SchedulerStats& st = sched.stats();
            sstats.chunks += st.chunks;
            sstats.samples += st.samples;
            sstats.wait_seconds += st.wait_seconds;
            sstats.served += st.served;
            computed += batch.count();
            if (rank == 0) check_output_still_there(comm, rep.out, out_identity);
            if (!monitor) continue;
            // The batch is done on every rank: its rows are in the file, rank 0 measures, all agree.
            pf.sync();
            MPI_Barrier(comm);
            int stop = 0;
            if (rank == 0) {
                const TargetMeasure m = measure_target_width(pf, L, sampler, scene, plan.rows(bi));
                failed_earlier = m.failed;
                stop = monitor->record(plan.batches[bi], m.width, MPI_Wtime() - t_start) ? 1 : 0;
                if (!o.quiet)
                    std::fprintf(stderr, "tribomc run: target %s: N = %lld, %s %.6g (goal %.6g)%s\n",
                                 scene.target.output.c_str(), static_cast<long long>(plan.batches[bi]),
                                 scene.target.st_width > 0 ? "widest ST CI" : "CI half-width", m.width,
                                 monitor->goal(),
                                 stop ? (monitor->met() ? ": met" : ": budget spent") : "");
            }
            MPI_Bcast(&stop, 1, MPI_INT, 0, comm);
            if (stop) break;
        }
        MPI_Bcast(&computed, 1, MPI_INT64_T, 0, comm);
        to_do = computed;
        comm_seconds += sstats.wait_seconds;
        io_seconds = pf.write_seconds() + (stager ? stager->write_seconds() : 0.0);
        if (stager) staged_bytes = stager->bytes_written();
        pf.close();
    }
    const double rss_rows = peak_rss_mb();
    const double t_red = MPI_Wtime();
    MPI_Barrier(comm);
    acc.reduce(comm, 0);
    comm_seconds += MPI_Wtime() - t_red;
    if (std::getenv("TRIBOMC_DEBUG_TIMING"))
        std::fprintf(stderr, "rank %d: %lld samples in %lld chunks, compute %.3f s, write %.3f s, chunk wait %.3f s, end barrier+reduce %.3f s\n",
                     rank, static_cast<long long>(sstats.samples), static_cast<long long>(sstats.chunks), compute_seconds,
                     io_seconds, sstats.wait_seconds, comm_seconds - sstats.wait_seconds);

    double sums[3] = {compute_seconds, io_seconds, comm_seconds}, tot[3] = {0, 0, 0};
    MPI_Reduce(sums, tot, 3, MPI_DOUBLE, MPI_SUM, 0, comm);
    std::int64_t mine[2] = {sstats.samples, sstats.chunks};
    std::vector<std::int64_t> all(static_cast<std::size_t>(2 * size));
    MPI_Gather(mine, 2, MPI_INT64_T, all.data(), 2, MPI_INT64_T, 0, comm);
    MPI_Reduce(&staged_bytes, &rep.events_staged_bytes, 1, MPI_INT64_T, MPI_SUM, 0, comm);

    // 4. Post-pass: scalar columns and series shared out round-robin; entries gathered to rank 0.
    const double t_post = MPI_Wtime();
    PostpassOptions po;
    po.exceed = scene.problem.outputs.exceed;
    po.level = scene.sensitivity.level;
    po.block_bytes = pre.memory.postpass_block_bytes;
    if (!sampler.all_rows_count()) po.counts = [&sampler](std::int64_t i) { return sampler.counts_for_summary(i); };
    po.replicates = sampler.design().replicates();
    po.replicate_of = [&sampler](std::int64_t i) { return sampler.design().replicate_of(i); };
    std::vector<int> my_scalars, my_series;
    for (int c = 0; c < nS; ++c)
        if (c % size == rank) my_scalars.push_back(c);
    for (int s = 0; s < static_cast<int>(L.series.size()); ++s)
        if ((nS + s) % size == rank) my_series.push_back(s);
    std::vector<char> packed;
    try {
        io::Handle f = io::open_file(rep.out, false);
        packed = pack(postpass(f, L, my_scalars, my_series, po));
        err = {};
    } catch (const std::exception& e) {
        err.capture(e);
    }
    int bad = err.kind, any_bad = 0;
    MPI_Allreduce(&bad, &any_bad, 1, MPI_INT, MPI_MAX, comm);
    if (any_bad) throw std::runtime_error(err.kind ? "post-pass: " + err.detail : "post-pass failed on another rank");
    int len = static_cast<int>(packed.size());
    std::vector<int> lens(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
    MPI_Gather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, 0, comm);
    std::vector<char> gathered;
    if (rank == 0) {
        int total = 0;
        for (int r = 0; r < size; ++r) {
            displs[static_cast<std::size_t>(r)] = total;
            total += lens[static_cast<std::size_t>(r)];
        }
        gathered.resize(static_cast<std::size_t>(total));
    }
    MPI_Gatherv(packed.data(), len, MPI_CHAR, gathered.data(), lens.data(), displs.data(), MPI_CHAR, 0, comm);
    std::vector<char>().swap(packed);  // memory: the series bands are held twice at most (preflight.hpp)
    // /run/accuracy (run_accuracy.hpp): collective; with solver.accuracy_pilot the pilot rows are
    // solved again at the run's setting and the tight one, so the samples stay as they are.
    const double t_accuracy = MPI_Wtime();
    const std::vector<SummaryEntry> accuracy = run_accuracy_entries(comm, scene, sampler);
    if (rank == 0 && !o.quiet && scene.problem.solver.accuracy_pilot > 0)
        std::fprintf(stderr, "tribomc run: accuracy pilot: %lld rows at this setting and the tight one in %.3g s\n",
                     static_cast<long long>(scene.problem.solver.accuracy_pilot), MPI_Wtime() - t_accuracy);
    MPI_Barrier(comm);  // every read-only handle is closed before rank 0 opens the file to write

    if (rank == 0) {
        try {
            std::vector<SummaryEntry> post;
            for (int r = 0; r < size; ++r) {
                auto es = unpack({gathered.data() + displs[static_cast<std::size_t>(r)],
                                  static_cast<std::size_t>(lens[static_cast<std::size_t>(r)])});
                post.insert(post.end(), std::make_move_iterator(es.begin()), std::make_move_iterator(es.end()));
            }
            std::vector<char>().swap(gathered);
            post.insert(post.end(), accuracy.begin(), accuracy.end());
            if (monitor) {
                const auto conv = monitor->entries();
                post.insert(post.end(), conv.begin(), conv.end());
            }
            // The final phase rewrites HDF5 metadata (vlen reasons, /events, /summary), which a
            // SIGKILL or a full disk halfway through would leave inconsistent. So it works on a
            // copy, OUT.finishing, reserved with its size, and renames it over OUT only when the
            // copy is complete: until then OUT is the rows phase's file (complete = 0, every row
            // in place), which --resume finishes. Costs one copy of the file and its disk space.
            namespace fs = std::filesystem;
            const std::string work = finishing_path(rep.out);
            std::error_code ec;
            fs::remove(work, ec);
            try {
                const std::int64_t reserve = finish_bytes_estimate(rep.out, L, post, stage_events != 0);
                if (!fs::copy_file(rep.out, work, fs::copy_options::overwrite_existing, ec))
                    throw std::runtime_error(fmt::format(
                        "not enough space to finish {}: copying it for the final phase failed ({}); the final phase "
                        "needs {} (a copy of the file and {} beside it), {} are free; every row is in the file "
                        "(complete = 0): free space and run again with --resume",
                        rep.out, ec.message(), format_bytes(static_cast<double>(fs::file_size(rep.out, ec) + reserve)),
                        format_bytes(static_cast<double>(reserve)),
                        format_bytes(static_cast<double>(free_space(rep.out)))));
                reserve_for_finish(work, rep.out, reserve);
                finish_file(work, rep.out, L, acc, post, test_model, po.level, size, MPI_Wtime() - t_start,
                            stage_events != 0, rep, scene);
                fs::rename(work, rep.out);
            } catch (...) {
                fs::remove(work, ec);
                throw;
            }
            // The file is complete: its staging files are no longer needed.
            if (L.events) std::filesystem::remove_all(events_staging_dir(rep.out));
        } catch (const std::exception& e) {
            err.capture(e);
        }
    }
    err.share(comm);
    MPI_Barrier(comm);

    double rss[2] = {rss_rows, peak_rss_mb()}, rss_max[2] = {0, 0};
    MPI_Reduce(rss, rss_max, 2, MPI_DOUBLE, MPI_MAX, 0, comm);
    rep.rss_rows_mb = rss_max[0];
    rep.rss_final_mb = rss_max[1];
    rep.computed = to_do;
    rep.wall_seconds = MPI_Wtime() - t_start;
    rep.compute_seconds = tot[0];
    rep.io_seconds = tot[1];
    rep.comm_seconds = tot[2];
    rep.postpass_seconds = MPI_Wtime() - t_post;
    for (int r = 0; r < size && rank == 0; ++r) {
        rep.rank_samples.push_back(all[static_cast<std::size_t>(2 * r)]);
        rep.rank_chunks.push_back(all[static_cast<std::size_t>(2 * r + 1)]);
    }
    std::int64_t failed_total = 0;
    MPI_Allreduce(&failed_rows, &failed_total, 1, MPI_INT64_T, MPI_SUM, comm);
    rep.failed = failed_total;
    const std::int64_t rows_run = resumed + to_do;  // a target run stops before its budget
    rep.ok = rows_run - failed_total;
    rep.exit_code = failed_total > 0 ? 3 : 0;
    if (rank == 0 && !o.quiet)
        std::fprintf(stderr, "tribomc run: %lld samples (%lld ok, %lld failed; %lld computed now) in %.3g s on %d rank%s -> %s\n",
                     static_cast<long long>(rows_run), static_cast<long long>(rep.ok), static_cast<long long>(rep.failed),
                     static_cast<long long>(to_do), rep.wall_seconds, size, size == 1 ? "" : "s", rep.out.c_str());
    if (rank == 0 && !o.quiet) {
        // Shares of the ranks' summed time in the row phase (compute + I/O + waiting for chunks).
        const double busy = rep.compute_seconds + rep.io_seconds + rep.comm_seconds;
        const double pct = busy > 0 ? 100.0 / busy : 0.0;
        std::fprintf(stderr,
                     "tribomc run: rank-seconds: compute %.3g, row I/O %.3g (%.2f%%), communication %.3g (%.2f%%); "
                     "post-pass %.3g s; peak RSS per rank %.1f MB (rows), %.1f MB (after post-pass)\n",
                     rep.compute_seconds, rep.io_seconds, rep.io_seconds * pct, rep.comm_seconds,
                     rep.comm_seconds * pct, rep.postpass_seconds, rep.rss_rows_mb, rep.rss_final_mb);
        if (L.events)
            std::fprintf(stderr, "tribomc run: events: %lld stored, %lld dropped (cap %lld per sample); %.3g MB staged this run; assembled in %.3g s\n",
                         static_cast<long long>(rep.events_stored), static_cast<long long>(rep.events_dropped),
                         static_cast<long long>(L.events_cap), static_cast<double>(rep.events_staged_bytes) / 1e6,
                         rep.events_seconds);
    }
    return rep;
}

}  // namespace tribomc::ensemble
