#include "fcplan/io/output_dir.hpp"

#include <fstream>
#include <random>

#include "fcplan/core/error.hpp"

namespace fcplan::io {
namespace fs = std::filesystem;

namespace {
std::string random_suffix() {
  std::random_device rd;
  std::mt19937_64 gen(rd());
  return std::to_string(gen() % 1000000000ULL);
}
}  // namespace

namespace {

// The path made absolute and normal, without a trailing separator; through symlinks where it can.
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(p, ec);
  if (ec || out.empty()) out = fs::absolute(p, ec).lexically_normal();
  if (out.filename().empty() && out.has_parent_path() && out != out.root_path()) out = out.parent_path();
  return out;
}

// Whether `inner` is `outer` or lies inside it, element by element.
bool within(const fs::path& inner, const fs::path& outer) {
  auto o = outer.begin();
  auto i = inner.begin();
  while (o != outer.end() && i != inner.end() && *o == *i) ++o, ++i;
  return o == outer.end();
}

}  // namespace

void StagedDir::check(fs::path final_dir, const std::vector<fs::path>& inputs) {
  StagedDir probe;
  probe.final_ = std::move(final_dir);
  probe.inputs_ = inputs;
  probe.normalise();
  probe.check_replaceable(probe.final_);
}

void StagedDir::normalise() {
  if (final_.filename().empty()) final_ = final_.parent_path();
  std::error_code ec;
  const fs::path here = resolved(fs::current_path(ec));
  if (!ec && within(here, resolved(final_)))
    throw InputError(final_.string() + ": is the current folder or holds it, which a run cannot replace; choose another --out");
}

StagedDir::StagedDir(fs::path final_dir, std::vector<fs::path> inputs)
    : final_(std::move(final_dir)), inputs_(std::move(inputs)) {
  normalise();
  check_replaceable(final_);
  const fs::path parent = final_.has_parent_path() ? final_.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw InputError(parent.string() + ": cannot create the output's parent folder: " + ec.message());
  tmp_ = parent / ("." + final_.filename().string() + ".tmp-" + random_suffix());
  fs::create_directory(tmp_, ec);
  if (ec) throw InputError(tmp_.string() + ": cannot create a temporary output folder: " + ec.message());
}

StagedDir::~StagedDir() {
  if (!committed_ && !tmp_.empty()) {
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }
}

void StagedDir::check_replaceable(const fs::path& target) const {
  std::error_code ec;
  if (!fs::exists(target, ec)) return;
  if (!fs::is_directory(target, ec)) throw InputError(target.string() + ": exists and is not a folder; choose another --out");
  const fs::path where = resolved(target);
  for (const fs::path& input : inputs_) {
    const fs::path file = resolved(input);
    if (within(file, where) && file != where)
      throw InputError(input.string() + ": lies inside the output folder " + target.string() +
                       ", which this run would replace as a whole; choose another --out, or move the file out");
  }
  if (fs::is_empty(target, ec) || fs::exists(target / "report.json", ec)) return;
  throw InputError(target.string() + ": the folder exists and is not an fcplan output folder (it holds no report.json); "
                   "a run replaces its output folder as a whole, so choose another --out, or empty or remove this folder");
}

void StagedDir::commit_as(const fs::path& other) {
  final_ = other;
  commit();
}

void StagedDir::commit() {
  std::error_code ec;
  fs::path old;
  check_replaceable(final_);
  if (fs::exists(final_)) {
    old = final_.parent_path() / ("." + final_.filename().string() + ".old-" + random_suffix());
    fs::rename(final_, old, ec);
    if (ec) throw InputError(final_.string() + ": cannot move the previous output aside: " + ec.message());
  }
  fs::rename(tmp_, final_, ec);
  if (ec) {
    if (!old.empty()) fs::rename(old, final_);  // put the previous output back
    throw InputError(final_.string() + ": cannot move the new output into place: " + ec.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);
}

void write_text_file(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) throw InputError(path.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw InputError(path.string() + ": cannot rename into place: " + ec.message());
}

}  // namespace fcplan::io
