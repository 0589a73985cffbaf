#pragma once
// The headers nearly every suite includes, precompiled once for all of them
// (tests/CMakeLists.txt, famvr_test_pch): parsing GoogleTest and nlohmann_json was
// about half of each suite's compile time. A suite still includes what it uses.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>
