// Crash-safe HDF5 output for every process: fixed datasets (reference geometry) and
// growing time series. The file is written in HDF5's single-writer/multiple-reader
// (SWMR) mode and flushed at the end of every completed step, so a run that is
// killed leaves a readable file up to its last flush (open it with h5py's
// swmr=True, or clear the flag with `h5clear -s FILE` as the launcher does).
//
// Usage: declare every dataset and series, then start(), then append rows and
// flush() once per completed step.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace mpsfem::io {

class H5Series {
 public:
  class Series;

  explicit H5Series(const std::filesystem::path& file);  // creates or truncates
  ~H5Series();
  H5Series(const H5Series&) = delete;
  H5Series& operator=(const H5Series&) = delete;

  // Before start(): attributes on the root group and fixed datasets. Paths may contain
  // groups ("fluid/points/position"); groups are created as needed.
  void attribute(const std::string& name, double value);
  void attribute(const std::string& name, std::int64_t value);
  void attribute(const std::string& name, const std::string& value);
  void fixed(const std::string& path, const std::vector<double>& values, const std::vector<std::uint64_t>& shape);
  void fixed(const std::string& path, const std::vector<std::int64_t>& values, const std::vector<std::uint64_t>& shape);

  // Before start(): a growing dataset of rows, each of shape `row` (empty row: scalars).
  Series& series(const std::string& path, const std::vector<std::uint64_t>& row, bool integer = false);

  void start();  // switches to SWMR writing; no new datasets after this
  void flush();  // makes everything appended so far durable and visible to readers

  // After start(), for a resumed run: appends to every series the leading rows of the dataset of the same
  // path in `from` (an earlier file of the same layout) whose tick is at most `last_tick`. A series' ticks
  // are the `tick` dataset of its nearest enclosing group that has one; a series without such a group gets
  // no rows, and one missing in `from` gets as many rows as its group's ticks of NaN (-1 for an integer
  // series), so that it stays row for row with them. Throws naming the dataset when its row shape differs.
  void carry_until(const std::filesystem::path& from, std::int64_t last_tick);

  const std::filesystem::path& file() const { return file_; }

  class Series {
   public:
    void append(const double* row);                 // row has the declared row size
    void append(const std::vector<double>& row);
    void append(double scalar);
    void append(std::int64_t scalar);               // integer series
    std::uint64_t rows() const { return rows_; }

   private:
    friend class H5Series;
    Series(std::int64_t dataset, std::string path, std::vector<std::uint64_t> row, bool integer);
    void write(const void* data, std::uint64_t rows = 1);
    void write_not_kept(std::uint64_t rows);  // NaN rows (-1 for an integer series)
    std::int64_t dataset_;
    std::string path_;
    std::vector<std::uint64_t> row_;
    std::uint64_t row_size_ = 1;
    bool integer_;
    std::uint64_t rows_ = 0;
  };

 private:
  std::int64_t group_for(const std::string& path);
  std::filesystem::path file_;
  std::int64_t handle_ = -1;
  bool started_ = false;
  std::vector<std::unique_ptr<Series>> series_;
};

// The whole of one dataset of an HDF5 file (an SWMR-written one too): its shape and its values as
// doubles. Throws naming the file and dataset when either cannot be read.
struct Dataset {
  std::vector<std::uint64_t> shape;
  std::vector<double> values;
  // The values split along the first axis: one row per entry of shape[0], each of the remaining
  // axes' product long (a rank-1 dataset gives rows of one value).
  std::vector<std::vector<double>> rows() const;
};
Dataset read_dataset(const std::filesystem::path& file, const std::string& path);

// Whether `file` opens as HDF5 and holds a dataset at `path` (false for a missing or unreadable file).
bool has_dataset(const std::filesystem::path& file, const std::string& path);

}  // namespace mpsfem::io
