#include "app/merge.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "film/film_file.h"
#include "film/output.h"
#include "film/placement.h"
#include "render/integrator.h"
#include "util/paths.h"

namespace rf {

int cmd_merge(const MergeArgs& m) {
  // everything checked before a pixel is read
  check_output_path(m.output, "-o");
  exr_compression_from_name(m.exr_compression);
  if (!m.png.empty()) {
    if (image_format_for(m.png, "--png") != ImageFormat::Png)
      throw std::invalid_argument("--png " + m.png + ": the file name must end in .png");
    check_output_path(m.png, "--png");
  }
  FileRoles roles;
  for (const std::string& in : m.inputs) roles.input(in, "a film to merge");
  roles.output(m.output, "-o");
  if (!m.png.empty()) roles.output(m.png, "--png");
  std::vector<FilmFile> files;
  for (const std::string& in : m.inputs) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(in, ec))
      throw std::invalid_argument(in + ": " +
                                  (std::filesystem::exists(in, ec) ? "not a regular file" : "no such file"));
    for (const FilmFile& f : files)
      if (std::filesystem::equivalent(f.path, in, ec))
        throw std::invalid_argument(in + " is given twice: its samples would count twice");
    files.push_back(read_film_file(in, merge_paths_per_sample));
  }
  const std::string conflict = merge_conflict(files);
  if (!conflict.empty()) throw std::invalid_argument("cannot merge: " + conflict);

  const FilmFile& first = files[0];
  FilmRequest fr;
  fr.width = first.width;
  fr.height = first.height;
  fr.memory_limit = m.film_memory.empty() ? 0 : parse_size(m.film_memory, "--film-memory");
  const std::string out_dir = std::filesystem::absolute(m.output).parent_path().string();
  std::error_code ec;
  if (!m.film_dir.empty() && !std::filesystem::is_directory(m.film_dir, ec))
    throw std::invalid_argument("--film-dir " + m.film_dir + ": no such directory");
  fr.disk_dir = m.film_dir.empty() ? out_dir : m.film_dir;
  std::string placement;
  std::unique_ptr<Film> film = place_film(fr, &placement);
  std::vector<IndexRange> ranges;
  for (const FilmFile& f : files) {
    if (!m.quiet) std::fprintf(stderr, "rayfilm: merge: adding %s\n", f.path.c_str());
    add_film_file(f, *film);
    ranges.insert(ranges.end(), f.provenance.ranges.begin(), f.provenance.ranges.end());
  }
  ranges = normalize_ranges(ranges);

  OutputOptions opt;
  opt.exposure = m.exposure;
  opt.exr_compression = m.exr_compression;
  opt.progress = !m.quiet;
  // what every input says alike (the integrator, the scene's name, ...), then the merge's own
  for (const auto& [k, v] : first.metadata) {
    bool same = k.rfind("rayfilm:", 0) == 0;
    for (const FilmFile& f : files) same = same && f.metadata.count(k) && f.metadata.at(k) == v;
    if (same) opt.metadata[k] = v;
  }
  const uint64_t samples = ranges_size(ranges);
  opt.metadata["rayfilm:samples"] = std::to_string(samples);
  opt.metadata["rayfilm:spp"] =
      std::to_string(static_cast<double>(samples) / (static_cast<double>(first.width) * first.height));
  std::string names;
  for (const FilmFile& f : files) names += (names.empty() ? "" : ", ") + f.path;
  opt.metadata["rayfilm:merged"] = std::to_string(files.size()) + " films: " + names;
  FilmProvenance prov = first.provenance;
  prov.paths[0] = film->paths(Estimator::Camera);
  prov.paths[1] = film->paths(Estimator::Light);
  prov.ranges = ranges;
  put_provenance(prov, opt.metadata);
  opt.metadata.erase("rayfilm:part");
  opt.metadata.erase("rayfilm:seconds");
  write_image(*film, m.output, opt);
  if (!m.png.empty()) write_image(*film, m.png, opt);
  std::printf("rayfilm merge\n");
  std::printf("  films           %zu, %dx%d, %llu samples in %zu range%s (%s)\n", files.size(), first.width,
              first.height, static_cast<unsigned long long>(samples), ranges.size(), ranges.size() == 1 ? "" : "s",
              format_ranges(ranges).c_str());
  std::printf("  film            %s; %s\n", placement.c_str(), film->storage().c_str());
  std::printf("  output          %s%s%s\n", m.output.c_str(), m.png.empty() ? "" : ", ", m.png.c_str());
  return 0;
}

}  // namespace rf
