#include "train/trainer.h"

#include <torch/nn/utils/clip_grad.h>
#include <torch/optim/adam.h>
#include <torch/types.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/dist.h"
#include "core/error.h"
#include "core/fs.h"
#include "core/plot.h"
#include "data/dataset.h"
#include "train/grad_reducer.h"
#include "train/losses.h"

namespace fs = std::filesystem;

namespace gm {

namespace {

double secondsBetween(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

std::string hms(double s) {
  char b[32];
  const int t = static_cast<int>(s);
  std::snprintf(b, sizeof(b), "%02d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return b;
}

struct LogRow {
  int epoch;
  double lr, samples_per_s, seconds;
  std::vector<std::pair<std::string, double>> train, val;
};

void writeLog(const std::string& path, const std::vector<LogRow>& rows) {
  if (rows.empty()) return;
  std::ostringstream os;
  os << "epoch,lr";
  for (auto& t : rows[0].train) os << ",train_" << t.first;
  for (auto& t : rows[0].val) os << ",val_" << t.first;
  os << ",samples_per_s,seconds\n";
  os.precision(8);
  for (const auto& r : rows) {
    os << r.epoch << "," << r.lr;
    for (auto& t : r.train) os << "," << t.second;
    for (auto& t : r.val) os << "," << t.second;
    os << "," << r.samples_per_s << "," << r.seconds << "\n";
  }
  writeFileAtomic(path, os.str());
}

// Rows of an earlier run's log up to `epoch` (for --resume).
std::vector<LogRow> readLog(const std::string& path, int upto) {
  std::vector<LogRow> rows;
  std::ifstream f(path);
  std::string header, line;
  if (!std::getline(f, header)) return rows;
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  while (std::getline(f, line)) {
    std::stringstream ls(line);
    std::vector<double> v;
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (v.size() != cols.size() || static_cast<int>(v[0]) > upto) continue;
    LogRow r{static_cast<int>(v[0]), v[1], v[v.size() - 2], v.back(), {}, {}};
    for (size_t i = 2; i + 2 < cols.size(); ++i) {
      if (cols[i].rfind("train_", 0) == 0) r.train.emplace_back(cols[i].substr(6), v[i]);
      if (cols[i].rfind("val_", 0) == 0) r.val.emplace_back(cols[i].substr(4), v[i]);
    }
    rows.push_back(r);
  }
  return rows;
}

void plotLog(const std::string& path, const std::string& kind, const std::vector<LogRow>& rows) {
  if (rows.empty()) return;
  std::vector<PlotSeries> series;
  auto add = [&](const std::string& name, bool val, size_t k) {
    PlotSeries s{name, {}, {}};
    for (const auto& r : rows) {
      s.x.push_back(r.epoch);
      s.y.push_back(val ? r.val[k].second : r.train[k].second);
    }
    series.push_back(s);
  };
  for (size_t k = 0; k < rows[0].train.size(); ++k)
    add("train " + rows[0].train[k].first, false, k);
  for (size_t k = 0; k < rows[0].val.size(); ++k) add("val " + rows[0].val[k].first, true, k);
  PlotOptions o;
  o.title = kind + " losses";
  o.xlabel = "epoch";
  o.log_y = true;
  writeLinePlot(path, series, o);
}

// One step's gradients on this rank's contiguous shard of batch b (its loss terms are
// shares of the global batch's): the sums over ranks of the gradients and of the terms
// are the global batch's, summed in buckets while backward runs (grad_reducer.h; the
// reducer is made at the first step, the terms travel in its last bucket). The time of
// each part is added to `phase`.
StepLoss gradientStep(Trainer& tr, const std::vector<int64_t>& b, torch::optim::Optimizer& opt,
                      std::unique_ptr<GradientReducer>& reducer, TrainResult::Phases& phase,
                      dist::Shard* shard) {
  const auto t0 = std::chrono::steady_clock::now();
  const dist::Shard sh = dist::shardOf(static_cast<int64_t>(b.size()));
  *shard = sh;
  dist::ShardScope scope(sh);
  StepLoss l =
      sh.size == sh.total
          ? tr.step(b)
          : tr.step(std::vector<int64_t>(b.begin() + sh.begin, b.begin() + sh.begin + sh.size));
  if (dist::active() && !reducer)
    reducer = std::make_unique<GradientReducer>(tr.module(), l.terms.size());
  if (reducer)
    reducer->begin(l.terms);
  else
    opt.zero_grad();
  const auto t1 = std::chrono::steady_clock::now();
  l.total.backward();
  const auto t2 = std::chrono::steady_clock::now();
  if (reducer) reducer->finish(&l.terms);
  phase.forward += secondsBetween(t0, t1);
  phase.backward += secondsBetween(t1, t2);
  phase.reduce += secondsBetween(t2, std::chrono::steady_clock::now());
  return l;
}

}  // namespace

std::vector<std::pair<std::string, double>> averageTerms(
    int64_t n, int64_t batch, const std::function<StepLoss(const std::vector<int64_t>&)>& loss) {
  torch::NoGradGuard ng;
  std::vector<std::pair<std::string, double>> acc;
  int64_t count = 0;
  for (int64_t s = 0; s < n; s += batch) {
    std::vector<int64_t> idx;
    for (int64_t i = s; i < std::min(n, s + batch); ++i) idx.push_back(i);
    const double w = static_cast<double>(idx.size());
    // Data parallel: every rank scores its shard of the batch, its terms are shares of the
    // batch's (summed over ranks once, below); a batch smaller than the group is scored
    // whole by every rank, each counting 1/world of it.
    StepLoss l;
    double share = 1;
    if (dist::world() > 1 && static_cast<int64_t>(idx.size()) >= dist::world()) {
      const dist::Shard sh = dist::shardOf(static_cast<int64_t>(idx.size()));
      dist::ShardScope scope(sh);
      l = loss(std::vector<int64_t>(idx.begin() + sh.begin, idx.begin() + sh.begin + sh.size));
    } else {
      l = loss(idx);
      share = 1.0 / dist::world();
    }
    if (acc.empty())
      for (auto& t : l.terms) acc.emplace_back(t.first, 0.0);
    for (size_t k = 0; k < acc.size(); ++k) acc[k].second += w * share * l.terms[k].second;
    count += static_cast<int64_t>(idx.size());
  }
  if (dist::active() && !acc.empty()) {
    auto t = torch::zeros({static_cast<int64_t>(acc.size())}, torch::kDouble);
    for (size_t k = 0; k < acc.size(); ++k) t[k] = acc[k].second;
    dist::allreduceSum(t);
    for (size_t k = 0; k < acc.size(); ++k) acc[k].second = t[k].item<double>();
  }
  for (auto& a : acc) a.second /= std::max<int64_t>(1, count);
  return acc;
}

void broadcastModule(torch::nn::Module& m) {
  if (!dist::active()) return;
  torch::NoGradGuard ng;
  std::vector<torch::Tensor> state;
  for (auto& p : m.parameters()) state.push_back(p.data());
  for (auto& b : m.buffers()) state.push_back(b.data());
  dist::broadcast(state);
}

TrainResult runTraining(Trainer& tr, const TrainOptions& opt) {
  const OptimConfig& oc = opt.optim;
  const std::string ckdir = (fs::path(opt.output_dir) / "checkpoints").string();
  ensureDirectory(ckdir);
  TrainResult res;
  res.log_csv = (fs::path(opt.output_dir) / "log.csv").string();
  res.plot_png = (fs::path(opt.output_dir) / "losses.png").string();
  // Data parallel: only rank 0 writes (config, log, plot, checkpoints) and prints.
  const bool lead = dist::rank() == 0;
  const bool quiet = opt.flags.quiet || !lead;
  if (lead) writeFileAtomic((fs::path(opt.output_dir) / "config.yaml").string(), opt.config_yaml);

  torch::optim::Adam adam(tr.module().parameters(), torch::optim::AdamOptions(oc.learning_rate));
  int start = 0;
  std::vector<LogRow> rows;
  const std::string last = (fs::path(ckdir) / "last.pt").string();
  if (opt.flags.resume) {
    if (!fs::exists(last))
      throw IoError(last + ": nothing to resume (no checkpoint in " + ckdir + ")");
    CheckpointInfo info = loadCheckpoint(last, tr.module(), &adam, tr.kind());
    start = info.epoch;
    rows = readLog(res.log_csv, start);
  } else if (!opt.flags.init_from.empty()) {
    loadCheckpoint(opt.flags.init_from, tr.module(), nullptr, tr.kind());
  }

  const int64_t n = tr.trainSize();
  if (n < oc.batch_size)
    throw ConfigError("optim.batch_size " + std::to_string(oc.batch_size) + " exceeds the " +
                      std::to_string(n) + " training items");
  if (oc.batch_size < dist::world())
    throw ConfigError("optim.batch_size " + std::to_string(oc.batch_size) +
                      " is the global batch: it must be at least the number of ranks (" +
                      std::to_string(dist::world()) + ")");
  // Every rank starts from rank 0's weights (fresh, resumed or fine-tuned alike); the
  // identical summed gradients and Adam steps keep them equal afterwards.
  std::unique_ptr<GradientReducer> reducer;  // data parallel only (made at the first step)
  broadcastModule(tr.module());
  dist::resetStats();
  int64_t steps = 0;
  auto t_all = std::chrono::steady_clock::now();
  double sps_sum = 0;
  for (int epoch = start; epoch < oc.num_epochs; ++epoch) {
    const double lr = oc.learning_rate * lrFactor(epoch, oc.num_epochs, oc.num_epochs_fix);
    for (auto& g : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
    // Everything random in this epoch follows from (seed, epoch).
    torch::manual_seed(static_cast<uint64_t>(oc.seed) * 1000003ull + epoch);
    BatchSampler sampler(n, oc.batch_size, oc.seed * 7919ull + epoch);
    auto t0 = std::chrono::steady_clock::now();
    tr.module().train();
    std::vector<std::pair<std::string, double>> sums;
    int64_t samples = 0, batches = 0;
    for (const auto& b : sampler.epoch()) {
      dist::Shard sh;
      StepLoss l = gradientStep(tr, b, adam, reducer, res.phase, &sh);
      auto t_update = std::chrono::steady_clock::now();
      // Stop rather than train on (and checkpoint) garbage; earlier checkpoints stay.
      if (!std::isfinite(l.terms.at(0).second))
        throw CheckError(tr.kind() + ": non-finite loss in epoch " + std::to_string(epoch + 1) +
                         " (batch " + std::to_string(batches + 1) +
                         "); the last good checkpoint is " + last);
      ++steps;
      if (oc.grad_clip > 0)
        torch::nn::utils::clip_grad_norm_(tr.module().parameters(), oc.grad_clip);
      adam.step();
      res.phase.update += secondsBetween(t_update, std::chrono::steady_clock::now());
      if (sums.empty())
        sums = l.terms;
      else
        for (size_t k = 0; k < sums.size(); ++k) sums[k].second += l.terms[k].second;
      samples += l.samples * sh.total / sh.size;  // the global batch's
      ++batches;
    }
    for (auto& s : sums) s.second /= std::max<int64_t>(1, batches);
    const double train_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    tr.module().eval();
    torch::manual_seed(static_cast<uint64_t>(oc.seed) * 1000003ull +
                       999999);  // same noise each epoch
    auto val = tr.validate();
    for (const auto& t : val)
      if (!std::isfinite(t.second))
        throw CheckError(tr.kind() + ": non-finite validation " + t.first + " after epoch " +
                         std::to_string(epoch + 1) + "; the last good checkpoint is " + last);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    LogRow row{epoch + 1, lr, samples / std::max(1e-9, train_s), sec, sums, val};
    rows.push_back(row);
    sps_sum += row.samples_per_s;
    res.epochs_run++;
    if (!quiet) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count();
      std::printf("%s epoch %d/%d  lr %.2e ", tr.kind().c_str(), epoch + 1, oc.num_epochs, lr);
      for (auto& s : sums) std::printf(" %s %.5f", s.first.c_str(), s.second);
      std::printf("  | val");
      for (auto& s : val) std::printf(" %s %.5f", s.first.c_str(), s.second);
      std::printf("  | %.0f samples/s  ETA %s\n", row.samples_per_s,
                  hms(elapsed / res.epochs_run * (oc.num_epochs - epoch - 1)).c_str());
      std::fflush(stdout);
    }
    if (lead) writeLog(res.log_csv, rows);
    const bool stopping = opt.flags.stop_after > 0 && res.epochs_run >= opt.flags.stop_after;
    const bool final = epoch + 1 == oc.num_epochs || stopping;
    if ((epoch + 1) % oc.save_every == 0 || final) {
      char name[32];
      std::snprintf(name, sizeof(name), "epoch-%04d.pt", epoch + 1);
      res.checkpoint = (fs::path(ckdir) / name).string();
      if (lead) {
        saveCheckpoint(res.checkpoint, tr.kind(), tr.module(), &adam, epoch + 1, oc.seed,
                       opt.config_yaml, tr.network());
        saveCheckpoint(last, tr.kind(), tr.module(), &adam, epoch + 1, oc.seed, opt.config_yaml,
                       tr.network());
      }
    }
    res.last_train = sums;
    res.last_val = val;
    if (stopping) break;
  }
  res.samples_per_s = res.epochs_run ? sps_sum / res.epochs_run : 0;
  const dist::Stats ds = dist::stats();
  res.ranks = dist::world();
  res.collective_seconds = ds.seconds;
  res.collective_bytes = ds.bytes;
  res.steps = steps;
  if (lead) plotLog(res.plot_png, tr.kind(), rows);
  // No rank leaves before rank 0's last checkpoint is on disk (a relaunch may resume it).
  dist::barrier();
  return res;
}

}  // namespace gm
