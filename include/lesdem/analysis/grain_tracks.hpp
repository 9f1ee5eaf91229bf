// SPDX-License-Identifier: MIT
// Trajectories of selected grains (by stable id) sampled at output times: the paper's
// pathlines of grains migrating to the horns (Fig. 10) and their travelled distances.
#pragma once
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "lesdem/analysis/statistics.hpp"
#include "lesdem/core/error.hpp"
#include "lesdem/io/checkpoint.hpp"
#include "lesdem/io/csv.hpp"

namespace lesdem::analysis {

/// Positions of a set of grains over time. Track every grain (e.g. all initial grains, so
/// that the ones ending in the horns can be chosen afterwards) or a few: memory is
/// 4 doubles per grain per record.
class GrainTracks {
 public:
  /// The sampled trajectory of one grain.
  struct Track {
    std::uint64_t id = 0;  ///< stable grain id
    /// Sample times (s) and positions (m), one entry per frame the grain was present in.
    ///@{
    std::vector<double> t, x, y, z;
    ///@}
    bool removed = false;  ///< absent from a later frame (left at the outlet)
  };

  /// Grains to follow (unique ids).
  explicit GrainTracks(std::span<const std::uint64_t> ids) {
    tracks_.reserve(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!slot_.emplace(ids[i], i).second)
        throw Error("grain track id", std::to_string(ids[i]), "unique ids");
      tracks_.push_back({ids[i], {}, {}, {}, {}, false});
    }
  }

  /// Records the followed grains found in this frame (ids N, positions interleaved 3N).
  /// A followed grain missing from the frame is marked removed and recorded no more.
  template <class Id>
  void record(double t, std::span<const Id> ids, std::span<const double> positions) {
    if (positions.size() != 3 * ids.size())
      throw Error("grain tracks positions length", std::to_string(positions.size()),
                  "3 x ids length (" + std::to_string(3 * ids.size()) + ")");
    seen_.assign(tracks_.size(), 0);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const auto it = slot_.find(static_cast<std::uint64_t>(ids[i]));
      if (it == slot_.end()) continue;
      Track& tr = tracks_[it->second];
      seen_[it->second] = 1;
      if (tr.removed) continue;
      tr.t.push_back(t);
      tr.x.push_back(positions[3 * i]);
      tr.y.push_back(positions[3 * i + 1]);
      tr.z.push_back(positions[3 * i + 2]);
    }
    for (std::size_t s = 0; s < tracks_.size(); ++s)
      if (!seen_[s] && !tracks_[s].t.empty()) tracks_[s].removed = true;
  }
  /// record() from a vector of ids.
  template <class Id>
  void record(double t, const std::vector<Id>& ids, std::span<const double> positions) {
    record(t, std::span<const Id>(ids), positions);
  }

  /// Every track, in the order of the ids given to the constructor.
  const std::vector<Track>& tracks() const { return tracks_; }
  /// The track of grain `id`; throws lesdem::Error for an id not followed.
  const Track& track(std::uint64_t id) const {
    const auto it = slot_.find(id);
    if (it == slot_.end()) throw Error("grain track id", std::to_string(id), "an id given to GrainTracks");
    return tracks_[it->second];
  }
  /// Distances travelled (net and path; z, x by minimum image when period_z, period_x > 0).
  TravelDistances distances(std::uint64_t id, double period_z = 0.0, double period_x = 0.0) const {
    const Track& tr = track(id);
    return travel_distances(tr.x, tr.z, period_z, period_x);
  }

  /// Long-format table: id, t, x, y, z (one row per record), for the listed ids or all.
  io::CsvTable table(std::span<const std::uint64_t> ids = {}) const {
    io::CsvTable tab({"id", "t", "x", "y", "z"});
    auto emit = [&](const Track& tr) {
      for (std::size_t r = 0; r < tr.t.size(); ++r)
        tab.add_row({static_cast<double>(tr.id), tr.t[r], tr.x[r], tr.y[r], tr.z[r]});
    };
    if (ids.empty()) for (const auto& tr : tracks_) emit(tr);
    else for (auto id : ids) emit(track(id));
    return tab;
  }

  /// Saves every track under `prefix`, for --resume.
  void save(io::CheckpointWriter& w, const std::string& prefix) const {
    std::vector<std::uint64_t> ids, lengths;
    std::vector<std::uint8_t> removed;
    std::vector<double> t, x, y, z;
    for (const auto& tr : tracks_) {
      ids.push_back(tr.id), lengths.push_back(tr.t.size()), removed.push_back(tr.removed ? 1 : 0);
      t.insert(t.end(), tr.t.begin(), tr.t.end());
      x.insert(x.end(), tr.x.begin(), tr.x.end());
      y.insert(y.end(), tr.y.begin(), tr.y.end());
      z.insert(z.end(), tr.z.begin(), tr.z.end());
    }
    w.put(prefix + "id", ids);
    w.put(prefix + "length", lengths);
    w.put(prefix + "removed", removed);
    w.put(prefix + "t", t);
    w.put(prefix + "x", x);
    w.put(prefix + "y", y);
    w.put(prefix + "z", z);
  }
  /// Restores tracks saved by save(); the followed ids must be the same.
  void load(const io::CheckpointReader& r, const std::string& prefix) {
    const auto ids = r.get_vector<std::uint64_t>(prefix + "id");
    const auto lengths = r.get_vector<std::uint64_t>(prefix + "length");
    const auto removed = r.get_vector<std::uint8_t>(prefix + "removed");
    const auto t = r.get_vector<double>(prefix + "t"), x = r.get_vector<double>(prefix + "x"),
               y = r.get_vector<double>(prefix + "y"), z = r.get_vector<double>(prefix + "z");
    bool same = ids.size() == tracks_.size() && lengths.size() == ids.size() && removed.size() == ids.size();
    for (std::size_t i = 0; same && i < ids.size(); ++i) same = ids[i] == tracks_[i].id;
    if (!same)
      throw Error("checkpoint grain tracks '" + prefix + "' in " + r.path(), "other grain ids",
                  "the ids followed by the GrainTracks being restored");
    std::size_t o = 0;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      const std::size_t n = static_cast<std::size_t>(lengths[i]);
      if (o + n > t.size() || x.size() != t.size() || y.size() != t.size() || z.size() != t.size())
        throw Error("checkpoint grain tracks '" + prefix + "' in " + r.path(), "inconsistent lengths",
                    "t, x, y, z holding every track's records");
      Track& tr = tracks_[i];
      const auto b = static_cast<std::ptrdiff_t>(o), e = static_cast<std::ptrdiff_t>(o + n);
      tr.t.assign(t.begin() + b, t.begin() + e);
      tr.x.assign(x.begin() + b, x.begin() + e);
      tr.y.assign(y.begin() + b, y.begin() + e);
      tr.z.assign(z.begin() + b, z.begin() + e);
      tr.removed = removed[i] != 0;
      o += n;
    }
  }

 private:
  std::vector<Track> tracks_;
  std::unordered_map<std::uint64_t, std::size_t> slot_;
  std::vector<std::uint8_t> seen_;
};

}  // namespace lesdem::analysis
