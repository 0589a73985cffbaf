#pragma once
// Where famvr finds its shipped files (data/, studies/) at run time, never from a path of
// the build machine compiled into the program:
//   1. the environment variable FAMVR_DATA_DIR (data) / FAMVR_STUDIES_DIR (studies), if set;
//   2. share/famvr/<what> beside the running executable's folder or one of its parents
//      (at most 4 levels up, from /proc/self/exe): an install has PREFIX/bin/famvr and
//      PREFIX/share/famvr/data; the build tree has the same layout (CMake links
//      BUILD/share/famvr/data to the source's data/ and BUILD/share/famvr/studies to the
//      source's studies-data/, cmake/FamvrInstall.cmake), so a build works without installing.
//
//   const std::string arm = DataDirectory() + "/arm.json";

#include <string>

namespace famvr {

/// The folder holding latex_fam.json and arm.json. Throws InputError naming every folder
/// searched when none is found (or when FAMVR_DATA_DIR names a missing folder).
std::string DataDirectory();
/// The folder holding the shipped studies (fig10.json, fig11.json, tune_csf.json, ...).
std::string StudiesDirectory();
/// The same without throwing (for default values of command-line options): "$FAMVR_DATA_DIR"
/// / "$FAMVR_STUDIES_DIR" when nothing is found, so a later open names what to set.
std::string DataDirectoryOrHint();
std::string StudiesDirectoryOrHint();
/// The folder holding the report scripts (plot.py, report.py); env FAMVR_REPORTS_DIR first.
std::string ReportsDirectory();
/// The running executable (readlink /proc/self/exe); empty when unavailable.
std::string ExecutablePath();

}  // namespace famvr
