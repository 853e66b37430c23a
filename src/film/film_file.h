// film_file.h: a rendered film as an EXR file that can be merged with others (rayfilm merge,
// docs/distributed.md). Beside the image, rayfilm writes into the EXR's header what the image
// depends on (the render's identity: scene content hash, integrator, size, depths, seed, ...),
// the film's path counts and the sample-index ranges it holds. Films of the same identity and
// disjoint ranges add: the sums are image x paths / (W H), the counts add, and the merged image
// is a render of the union of the ranges.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "film/film.h"
#include "util/index_range.h"

namespace rf {

// What a film file says about itself.
struct FilmProvenance {
  std::vector<std::pair<std::string, std::string>> identity;  // as render/checkpoint.h builds it
  uint64_t paths[2] = {0, 0};                                 // the film's path counts (Estimator order)
  std::vector<IndexRange> ranges;                             // the sample indices it holds
};

// The EXR header attributes for `p` (rayfilm:id:NAME, rayfilm:camera_paths, rayfilm:light_paths,
// rayfilm:index_ranges), added to `metadata`.
void put_provenance(const FilmProvenance& p, std::map<std::string, std::string>& metadata);

struct FilmFile {
  std::string path;
  int width = 0, height = 0;
  std::map<std::string, std::string> metadata;  // every string attribute of the header
  FilmProvenance provenance;
};

// Reads the header of a film written by rayfilm. Throws std::invalid_argument naming the file
// when it is no OpenEXR file, has no float32 R, G, B channels (an --exr-half image cannot be
// summed exactly), or lacks rayfilm's provenance (a Markov-chain render, another program's image).
// What one sample of `integrator` adds to a film's counts, camera and light paths, into `out`;
// false for a name that is no integrator whose films merge. The render layer gives it
// (render/integrator.h, merge_paths_per_sample): the film layer knows no integrator.
using PathsPerSample = bool (*)(const std::string& integrator, uint64_t out[2]);
// ... and throws when its counts are not those of its ranges' samples by `paths_per_sample`.
FilmFile read_film_file(const std::string& path, PathsPerSample paths_per_sample);

// The first reason the files cannot be merged (sizes, identities, overlapping ranges), naming
// the two files, or "" when they can.
std::string merge_conflict(const std::vector<FilmFile>& files);

// Adds the file's image into `film` as sums (pixel x paths / (W H), by bands of rows) and its
// path counts. The film must have the file's size.
void add_film_file(const FilmFile& file, Film& film);

}  // namespace rf
