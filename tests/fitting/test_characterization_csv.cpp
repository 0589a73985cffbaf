// Lab CSV as labs write it (issue 17): BOM, CRLF / CR, quoted cells, comments, extra columns
// (one warning listing them), semicolon separators, units from the header (Pa, kPa, bar, psi;
// N, lbf; strain fraction or percent). The same data in every form gives the same fit, and
// errors show invisible characters escaped.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <tuple>

#include "base/input_error.h"
#include "fitting/actuator_fit.h"
#include "fitting/characterization_csv.h"

namespace famvr {
namespace {

const std::string kShipped = std::string(FAMVR_SOURCE_DIR) + "/data/latex_characterization.csv";

std::string Number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

/// The rows of `data` (one per line of the source: pressure, force or empty, strain or empty).
struct Row {
  double pressure_pa;
  std::string force_n, strain;
};
std::vector<Row> Rows(const CharacterizationData& data) {
  std::map<int, Row> rows;
  for (const Measurement& m : data.blocked_force) rows[m.line] = {m.pressure_pa, Number(m.value), rows[m.line].strain};
  for (const Measurement& m : data.free_strain) {
    rows[m.line].pressure_pa = m.pressure_pa;
    rows[m.line].strain = Number(m.value);
  }
  std::vector<Row> out;
  for (auto& [line, row] : rows) out.push_back(row);
  return out;
}

/// The same rows as a spreadsheet export: BOM, CRLF, a comment, quoted header and cells, an extra
/// "trial" column first and a "notes" column with a quoted comma, pressure in psi, force in lbf,
/// strain in percent.
std::string SpreadsheetForm(const std::vector<Row>& rows, const std::string& eol, char sep) {
  std::string s = "\xEF\xBB\xBF# exported by the rig" + eol;
  s += std::string("\"trial\"") + sep + "\"Pressure_psi\"" + sep + "\"blocked_force_lbf\"" + sep +
       "\"free_strain_percent\"" + sep + "notes" + eol;
  int trial = 1;
  for (const Row& r : rows) {
    s += std::to_string(trial++) + sep + " \"" + Number(r.pressure_pa / 6894.757293168361) + "\"" + sep +
         (r.force_n.empty() ? "" : Number(std::stod(r.force_n) / 4.4482216152605)) + sep +
         (r.strain.empty() ? "" : std::string("\"") + Number(std::stod(r.strain) * 100.0) + "\"") + sep +
         "\"ok, dry\"" + eol;
    if (trial == 5) s += "   # a comment between rows" + eol + eol;
  }
  return s;
}

void ExpectSameFit(const FitSummary& a, const FitSummary& b, const std::string& form) {
  ASSERT_TRUE(a.blocked_force && b.blocked_force && a.free_strain && b.free_strain) << form;
  for (const auto& [x, y] : {std::pair{&*a.blocked_force, &*b.blocked_force}, {&*a.free_strain, &*b.free_strain}}) {
    EXPECT_EQ(x->n, y->n) << form;
    const auto cx = x->curve.coefficients(), cy = y->curve.coefficients();
    ASSERT_EQ(cx.size(), cy.size()) << form;
    for (size_t k = 0; k < cx.size(); ++k) EXPECT_NEAR(cy[k], cx[k], 1e-9 * std::abs(cx[k])) << form << " c" << k;
  }
}

TEST(LabCsv, EveryFormOfTheSameDataGivesTheSameFit) {
  const CharacterizationData canonical = ReadCharacterizationCsv(kShipped);
  const std::vector<Row> rows = Rows(canonical);
  ASSERT_GE(rows.size(), 40u);
  const FitSummary reference = FitCharacterization(canonical, FitOptions{});
  EXPECT_TRUE(canonical.warnings.empty());
  int forms = 0;
  for (const auto& [eol, sep, name] : {std::tuple{std::string("\r\n"), ',', "CRLF, commas"},
                                       {std::string("\n"), ';', "LF, semicolons"},
                                       {std::string("\r"), ',', "CR (old Mac), commas"}}) {
    const std::string text = SpreadsheetForm(rows, eol, sep);
    const CharacterizationData data = ParseCharacterizationCsv(text, "lab.csv");
    ASSERT_EQ(data.blocked_force.size(), canonical.blocked_force.size()) << name;
    ASSERT_EQ(data.free_strain.size(), canonical.free_strain.size()) << name;
    for (size_t i = 0; i < data.blocked_force.size(); ++i) {
      EXPECT_NEAR(data.blocked_force[i].pressure_pa, canonical.blocked_force[i].pressure_pa,
                  1e-12 * canonical.blocked_force[i].pressure_pa)
          << name;
      EXPECT_NEAR(data.blocked_force[i].value, canonical.blocked_force[i].value, 1e-12 * 400) << name;
    }
    ASSERT_EQ(data.warnings.size(), 1u) << name;  // one warning, listing both extra columns
    EXPECT_NE(data.warnings[0].find("\"trial\""), std::string::npos) << data.warnings[0];
    EXPECT_NE(data.warnings[0].find("\"notes\""), std::string::npos) << data.warnings[0];
    EXPECT_NE(data.warnings[0].find("2 extra columns"), std::string::npos) << data.warnings[0];
    ExpectSameFit(reference, FitCharacterization(data, FitOptions{}), name);
    ++forms;
  }
  EXPECT_EQ(forms, 3);
}

TEST(LabCsv, UnitsComeFromTheHeader) {
  const auto pressure = [](const std::string& column, const std::string& value) {
    return ParseCharacterizationCsv(column + ",free_strain\n" + value + ",0.1\n", "u.csv")
        .free_strain.at(0)
        .pressure_pa;
  };
  EXPECT_DOUBLE_EQ(pressure("pressure_Pa", "600000"), 600e3);
  EXPECT_DOUBLE_EQ(pressure("pressure_kPa", "600"), 600e3);
  EXPECT_DOUBLE_EQ(pressure("pressure_bar", "6"), 600e3);
  EXPECT_DOUBLE_EQ(pressure("PRESSURE_KPA", "600"), 600e3);
  EXPECT_NEAR(pressure("pressure_psi", "100"), 689475.7293168361, 1e-6);  // 100 psi, NIST
  const auto force = [](const std::string& column) {
    return ParseCharacterizationCsv("pressure_kPa," + column + "\n600,100\n", "u.csv").blocked_force.at(0).value;
  };
  EXPECT_DOUBLE_EQ(force("blocked_force_N"), 100.0);
  EXPECT_DOUBLE_EQ(force("force_N"), 100.0);
  EXPECT_NEAR(force("blocked_force_lbf"), 444.82216152605, 1e-9);
  EXPECT_DOUBLE_EQ(
      ParseCharacterizationCsv("pressure_kPa,free_strain_percent\n600,25\n", "u.csv").free_strain.at(0).value, 0.25);
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseCharacterizationCsv(text, "lab.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LabCsv, ErrorsShowInvisibleCharactersEscaped) {
  // A no-break space inside a number (a spreadsheet's thousands separator).
  std::string m = ErrorOf(
      "pressure_kPa,blocked_force_N\n600,1\xC2\xA0"
      "00\n");
  EXPECT_NE(m.find("lab.csv:2"), std::string::npos) << m;
  EXPECT_NE(m.find("1\\u{00A0}00"), std::string::npos) << m;
  EXPECT_EQ(m.find("\xC2\xA0"), std::string::npos) << m;
  // A zero-width space and a byte-order mark in the middle of the file, a control character.
  m = ErrorOf(
      "pressure_kPa,free_strain\n600,\xE2\x80\x8B"
      "0.2\n");
  EXPECT_NE(m.find("\\u{200B}0.2"), std::string::npos) << m;
  m = ErrorOf(
      "pressure_kPa,free_strain\n\xEF\xBB\xBF"
      "600,0.2\n");
  EXPECT_NE(m.find("\\u{FEFF}600"), std::string::npos) << m;
  m = ErrorOf("pressure_kPa,free_strain\n600,0.2\x01\n");
  EXPECT_NE(m.find("0.2\\x01"), std::string::npos) << m;
  // Invalid UTF-8 (a Latin-1 degree sign) is shown as its byte.
  m = ErrorOf("pressure_kPa,free_strain\n600\xB0,0.2\n");
  EXPECT_NE(m.find("600\\xB0"), std::string::npos) << m;
  EXPECT_EQ(EscapeInvisible("plain text, 371 N, \xCE\xB5 = 0.25"), "plain text, 371 N, \xCE\xB5 = 0.25");
}

TEST(LabCsv, MeasurementColumnsWithUnknownUnitsAreErrors) {
  EXPECT_NE(ErrorOf("pressure_mmHg,free_strain\n1,0.1\n").find("pressure needs a known unit"), std::string::npos);
  EXPECT_NE(ErrorOf("pressure_kPa,force_kgf\n1,1\n").find("force needs a known unit"), std::string::npos);
  EXPECT_NE(ErrorOf("pressure_kPa,free_strain_mm\n1,1\n").find("free strain is a fraction"), std::string::npos);
  EXPECT_NE(ErrorOf("pressure_kPa,blocked_force_N,force_lbf\n1,1,1\n").find("duplicate column"), std::string::npos);
  EXPECT_NE(ErrorOf("pressure_kPa,free_strain\n\"600,0.1\n").find("not closed"), std::string::npos);
  EXPECT_NE(ErrorOf("pressure_kPa,free_strain\n\"600\"x,0.1\n").find("after the closing quote"), std::string::npos);
  // Extra columns alone are not measurements.
  EXPECT_NE(ErrorOf("pressure_kPa,trial\n600,1\n").find("no measurement column"), std::string::npos);
}

TEST(LabCsv, AQuotedNoteMaySpanLines) {
  // A notes cell with a line break (spreadsheets allow one): the rows after it keep their lines.
  const CharacterizationData d = ParseCharacterizationCsv(
      "pressure_kPa,blocked_force_N,notes\r\n100,10,\"first\r\nsecond, line\"\r\n200,20,ok\r\n", "lab.csv");
  ASSERT_EQ(d.blocked_force.size(), 2u);
  EXPECT_EQ(d.blocked_force[0].line, 2);
  EXPECT_EQ(d.blocked_force[1].line, 4);
  EXPECT_EQ(d.blocked_force[1].pressure_pa, 200e3);
  EXPECT_EQ(d.blocked_force[1].value, 20.0);
  const std::string m = ErrorOf("pressure_kPa,blocked_force_N,notes\n100,10,\"a\nb\"\n200,x,ok\n");
  EXPECT_NE(m.find("lab.csv:4: blocked_force: \"x\" is not a number"), std::string::npos) << m;
}

}  // namespace
}  // namespace famvr
