#include "studies/export/mat_export.h"

#include <matio.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "base/input_error.h"
#include "base/input_files.h"
#include "studies/export/csv_table.h"
#include "studies/export/matlab_names.h"
#include "studies/io/json_fields.h"

namespace famvr {

namespace {

namespace fs = std::filesystem;

struct MatVarFree {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatVar = std::unique_ptr<matvar_t, MatVarFree>;

/// The original -> MATLAB names of one variable's fields (deduplicated, in first-seen order).
struct NameLog {
  std::vector<std::string> matlab, original;
  std::set<std::pair<std::string, std::string>> seen;
  void Add(const std::string& m, const std::string& o) {
    if (seen.insert({m, o}).second) {
      matlab.push_back(m);
      original.push_back(o);
    }
  }
};

MatVar Checked(matvar_t* v, const std::string& what) {
  if (v == nullptr) throw std::runtime_error("libmatio could not create " + what);
  return MatVar(v);
}

MatVar DoubleMatrix(const char* name, size_t rows, size_t cols, const std::vector<double>& column_major) {
  size_t dims[2] = {rows, cols};
  return Checked(Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims,
                               column_major.empty() ? nullptr : const_cast<double*>(column_major.data()), 0),
                 "a double array");
}

/// `text` as valid UTF-8 (each invalid byte, overlong form or surrogate replaced by U+FFFD) and
/// its number of code points.
std::string ValidUtf8(const std::string& text, size_t* code_points) {
  std::string out;
  *code_points = 0;
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
    char32_t cp = length == 1 ? c : length == 2 ? c & 0x1F : length == 3 ? c & 0x0F : c & 0x07;
    bool valid = length > 0 && i + length <= text.size();
    for (int k = 1; valid && k < length; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      valid = (cc >> 6) == 0x2;
      cp = (cp << 6) | (cc & 0x3F);
    }
    valid = valid && !(length == 2 && cp < 0x80) && !(length == 3 && cp < 0x800) && !(length == 4 && cp < 0x10000) &&
            !(cp >= 0xD800 && cp <= 0xDFFF) && cp <= 0x10FFFF;
    if (valid) {
      out.append(text, i, length);
      i += length;
    } else {
      out += "\xEF\xBF\xBD";  // U+FFFD
      ++i;
    }
    ++*code_points;
  }
  return out;
}

/// The texts of the MAT-file being written: a char array refers to its bytes (libmatio copies
/// dims x 1 bytes, not the UTF-8 bytes of dims characters), so they live until the file is closed.
thread_local std::deque<std::string>* g_texts = nullptr;

/// The one MAT string writer: a 1 x n char array of n characters stored as their UTF-8 bytes
/// (miUTF8, as scipy.io.savemat writes text), which MATLAB and scipy.io.loadmat read back as the
/// text for any UTF-8 (UTF-8 bytes as n miUINT8 chars are Latin-1 to MATLAB and unreadable to
/// scipy beyond ASCII).
MatVar Text(const char* name, const std::string& text) {
  size_t characters = 0;
  g_texts->push_back(ValidUtf8(text, &characters));
  std::string& bytes = g_texts->back();
  size_t dims[2] = {characters == 0 ? 0u : 1u, characters};
  return Checked(Mat_VarCreate(name, MAT_C_CHAR, MAT_T_UTF8, 2, dims, bytes.empty() ? nullptr : bytes.data(),
                               MAT_F_DONT_COPY_DATA),
                 "a char array");
}

MatVar Logical(const char* name, const std::vector<unsigned char>& values) {
  size_t dims[2] = {1, values.size()};
  return Checked(Mat_VarCreate(name, MAT_C_UINT8, MAT_T_UINT8, 2, dims,
                               values.empty() ? nullptr : const_cast<unsigned char*>(values.data()), MAT_F_LOGICAL),
                 "a logical array");
}

/// A cell rows x cols owning `items` (column-major).
MatVar Cell(const char* name, size_t rows, size_t cols, std::vector<MatVar> items) {
  size_t dims[2] = {rows, cols};
  std::vector<matvar_t*> pointers;
  for (MatVar& item : items) pointers.push_back(item.get());
  MatVar cell =
      Checked(Mat_VarCreate(name, MAT_C_CELL, MAT_T_CELL, 2, dims, pointers.empty() ? nullptr : pointers.data(), 0),
              "a cell array");
  for (MatVar& item : items) item.release();  // owned by the cell now
  return cell;
}

/// A 1 x 1 struct with the given (already valid, distinct) field names and values.
MatVar Struct(const char* name, const std::vector<std::string>& fields, std::vector<MatVar> values) {
  std::vector<const char*> names;
  for (const std::string& f : fields) names.push_back(f.c_str());
  names.push_back(nullptr);
  size_t dims[2] = {1, 1};
  MatVar s = Checked(Mat_VarCreateStruct2(name, 2, dims, names.data()), "a struct");
  for (size_t i = 0; i < fields.size(); ++i) {
    Mat_VarSetStructFieldByName(s.get(), fields[i].c_str(), 0, values[i].release());
  }
  return s;
}

double JsonNumber(const nlohmann::json& v) {
  return v.is_null() ? std::numeric_limits<double>::quiet_NaN() : v.get<double>();
}

bool AllNumbers(const nlohmann::json& array) {
  return std::all_of(array.begin(), array.end(), [](const nlohmann::json& v) { return v.is_number() || v.is_null(); });
}

MatVar FromJson(const char* name, const nlohmann::json& v, const std::string& path, const std::string& mpath,
                NameLog& log);

MatVar FromJsonObject(const char* name, const nlohmann::json& object, const std::string& path, const std::string& mpath,
                      NameLog& log) {
  MatlabNameSet names;
  std::vector<std::string> fields;
  std::vector<MatVar> values;
  for (auto it = object.begin(); it != object.end(); ++it) {
    const std::string field = names.Add(it.key());
    const std::string original_path = path.empty() ? it.key() : path + "." + it.key();
    const std::string matlab_path = mpath.empty() ? field : mpath + "." + field;
    log.Add(matlab_path, original_path);
    fields.push_back(field);
    values.push_back(FromJson(field.c_str(), it.value(), original_path, matlab_path, log));
  }
  return Struct(name, fields, std::move(values));
}

MatVar FromJson(const char* name, const nlohmann::json& v, const std::string& path, const std::string& mpath,
                NameLog& log) {
  if (v.is_object()) return FromJsonObject(name, v, path, mpath, log);
  if (v.is_string()) return Text(name, v.get<std::string>());
  if (v.is_boolean()) return Logical(name, {static_cast<unsigned char>(v.get<bool>())});
  if (v.is_number() || v.is_null()) return DoubleMatrix(name, 1, 1, {JsonNumber(v)});
  // An array.
  if (v.empty()) return DoubleMatrix(name, 0, 0, {});
  if (AllNumbers(v)) {
    std::vector<double> values;
    for (const nlohmann::json& x : v) values.push_back(JsonNumber(x));
    return DoubleMatrix(name, 1, values.size(), values);
  }
  if (std::all_of(v.begin(), v.end(), [](const nlohmann::json& x) { return x.is_boolean(); })) {
    std::vector<unsigned char> values;
    for (const nlohmann::json& x : v) values.push_back(x.get<bool>());
    return Logical(name, values);
  }
  const size_t cols = v.front().is_array() ? v.front().size() : 0;
  if (cols > 0 && std::all_of(v.begin(), v.end(), [cols](const nlohmann::json& x) {
        return x.is_array() && x.size() == cols && AllNumbers(x);
      })) {
    const size_t rows = v.size();
    std::vector<double> values(rows * cols);
    for (size_t i = 0; i < rows; ++i) {
      for (size_t j = 0; j < cols; ++j) values[j * rows + i] = JsonNumber(v[i][j]);
    }
    return DoubleMatrix(name, rows, cols, values);
  }
  std::vector<MatVar> items;
  for (const nlohmann::json& x : v) items.push_back(FromJson(nullptr, x, path + "{:}", mpath + "{:}", log));
  const size_t count = items.size();  // before the vector is moved into the call
  return Cell(name, 1, count, std::move(items));
}

MatVar FromCsv(const char* name, const CsvTable& table, NameLog& log) {
  MatlabNameSet names;
  std::vector<std::string> fields;
  std::vector<MatVar> values;
  const size_t n = table.rows.size();
  for (size_t c = 0; c < table.columns.size(); ++c) {
    const std::string field = names.Add(table.columns[c]);
    log.Add(field, table.columns[c]);
    fields.push_back(field);
    std::vector<double> numbers(n, std::numeric_limits<double>::quiet_NaN());
    bool numeric = true, any = false;
    for (size_t r = 0; r < n && numeric; ++r) {
      const std::string& text = table.rows[r][c];
      if (text.empty()) continue;
      any = true;
      numeric = ParseCsvNumber(text, &numbers[r]);
    }
    if (numeric && (any || n == 0)) {
      values.push_back(DoubleMatrix(field.c_str(), n, 1, numbers));
    } else {
      std::vector<MatVar> cells;
      for (size_t r = 0; r < n; ++r) cells.push_back(Text(nullptr, table.rows[r][c]));
      values.push_back(Cell(field.c_str(), n, 1, std::move(cells)));
    }
  }
  return Struct(name, fields, std::move(values));
}

void CellTexts(const std::vector<std::string>& texts, std::vector<MatVar>* out) {
  for (const std::string& t : texts) out->push_back(Text(nullptr, t));
}

}  // namespace

MatExportSummary ExportFolderToMat(const std::string& dir, const std::string& mat_path) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not a folder");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir).generic_string();
    const std::string ext = e.path().extension().string();
    if (ext != ".csv" && ext != ".json") continue;
    if (rel.size() >= 12 && rel.compare(rel.size() - 12, 12, ".partial.csv") == 0) continue;
    if (rel.ends_with(".mat.json")) continue;  // an export's own record (cmd_export.cpp), not a result
    files.push_back(rel);
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir + ": no .csv or .json file to export");

  // Variable names: the path without its extension, unless two files share it.
  std::map<std::string, int> stems;
  for (const std::string& f : files) ++stems[f.substr(0, f.rfind('.'))];
  MatlabNameSet variable_names;
  variable_names.Add("famvr_names");  // reserved for the name map

  RequireNotAnInput(mat_path);  // the output never replaces a file of DIR (base/input_files.h)
  const std::string tmp = mat_path + ".tmp";
  errno = 0;
  mat_t* mat = Mat_CreateVer(tmp.c_str(), nullptr, MAT_FT_MAT5);
  if (mat == nullptr) {
    throw InputError(mat_path + ": cannot create the MAT-file" +
                     (errno != 0 ? ": " + ErrnoText(errno) : std::string()));
  }
  MatExportSummary summary;
  std::deque<std::string> texts;  // the bytes of every char array, until the file is closed
  g_texts = &texts;
  struct ResetTexts {
    ~ResetTexts() { g_texts = nullptr; }
  } reset_texts;
  std::vector<std::string> map_fields;
  std::vector<MatVar> map_values;
  try {
    for (const std::string& f : files) {
      const std::string stem = f.substr(0, f.rfind('.'));
      const std::string variable = variable_names.Add(stems[stem] > 1 ? f : stem);
      const std::string path = (fs::path(dir) / f).string();
      NameLog log;
      MatVar var;
      if (f.ends_with(".csv")) {
        var = FromCsv(variable.c_str(), ReadCsvTable(path), log);
      } else {
        var = FromJson(variable.c_str(), ReadJsonFile(path), "", "", log);
      }
      if (Mat_VarWrite(mat, var.get(), MAT_COMPRESSION_NONE) != 0) {
        throw InputError(mat_path + ": libmatio could not write variable " + variable);
      }
      std::vector<MatVar> matlab_cells, original_cells;
      CellTexts(log.matlab, &matlab_cells);
      CellTexts(log.original, &original_cells);
      std::vector<MatVar> entry;
      entry.push_back(Text("file", f));
      entry.push_back(Cell("matlab", log.matlab.size(), 1, std::move(matlab_cells)));
      entry.push_back(Cell("original", log.original.size(), 1, std::move(original_cells)));
      map_fields.push_back(variable);
      map_values.push_back(Struct(variable.c_str(), {"file", "matlab", "original"}, std::move(entry)));
      summary.files.push_back(f);
      summary.variables.push_back(variable);
    }
    MatVar names = Struct("famvr_names", map_fields, std::move(map_values));
    if (Mat_VarWrite(mat, names.get(), MAT_COMPRESSION_NONE) != 0) {
      throw InputError(mat_path + ": libmatio could not write famvr_names");
    }
  } catch (...) {
    Mat_Close(mat);
    fs::remove(tmp, ec);
    throw;
  }
  Mat_Close(mat);
  try {
    RequireNotAnInput(mat_path);  // again, now that DIR's files are read (--mat DIR/summary.json)
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fs::rename(tmp, mat_path, ec);
  if (ec) {
    const std::string reason = ec.message();  // before the cleanup below resets ec
    fs::remove(tmp, ec);
    throw InputError(mat_path + ": cannot write (" + reason + ")");
  }
  return summary;
}

}  // namespace famvr
