// The identification wizard end to end on the simulated rig: the locked actuator's ARX model
// with its pole-zero map, the force loop's and the joint's measured responses over the model's
// and the design's, the designed joint bandwidth and margin against their closed forms, Save
// (a parameter set of kind model) and the CSV / JSON export; a wrong step says why, saves nothing.
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QElapsedTimer>
#include <QPushButton>
#include <QTabWidget>
#include <QTemporaryDir>

#include "app/gui/identificationWizard.h"
#include "db/runDatabase.h"
#include "widgets/identificationPlots.h"

#include "tests/app/wizardTestFixture.h"

namespace rigbench::app {
namespace {

using namespace wizardTest;  // NOLINT(google-build-using-namespace): the shared fixture

constexpr double kPi = 3.14159265358979323846;

// The number after `key` in `text` (e.g. "Kp 123.4 1/s^2" -> 123.4).
double numberAfter(const QString& text, const QString& key) {
  const int at = text.indexOf(key);
  EXPECT_GE(at, 0) << key.toStdString() << " not in " << text.toStdString();
  return text.mid(at + key.size()).trimmed().section(QLatin1Char(' '), 0, 0).toDouble();
}

TEST(IdentificationWizard, IdentifiesTheSimulatedRigAndShowsMeasuredBesideModelAndDesign) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = simulatedRig(dir);
  IdentificationWizard wizard(rig);
  wizard.show();
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("identificationWizard_settings.png"));
  wizard.next();
  ASSERT_EQ(wizard.currentId(), IdentificationWizard::RunPageId);
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 300000));
  ASSERT_TRUE(wizard.outcome() && wizard.outcome()->completed) << wizard.runMessage().toStdString();
  wizard.next();
  ASSERT_EQ(wizard.currentId(), IdentificationWizard::ResultPageId);
  const IdentificationWizardOutcome& o = *wizard.outcome();

  // Actuator: the chosen ARX model's poles (na of them) beside eq. 2.14's ten, all inside the unit
  // circle (the locked actuator is stable); the measured response over four curves.
  ASSERT_TRUE(o.actuator);
  const int na = o.actuator->selection.chosen.model.orders.na;
  EXPECT_EQ(o.actuator->poles.size(), static_cast<std::size_t>(na));
  EXPECT_EQ(wizard.poleZeroMap()->poleCount(), na + 10);
  for (const auto& p : o.actuator->poles) EXPECT_LT(std::abs(p), 1.0);
  EXPECT_EQ(wizard.actuatorBode()->seriesCount(), 4);
  EXPECT_TRUE(wizard.summaryText(QStringLiteral("actuator")).contains(QStringLiteral("held out")));
  wizard.resultTabs()->setCurrentIndex(0);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("identificationWizard_actuator.png"));

  // Force loop: measured T and the model's T (identified ARX behind K_a K_f); the loop behind
  // the measured T is stable with a positive phase margin.
  ASSERT_TRUE(o.forceLoop);
  EXPECT_EQ(wizard.forceLoopBode()->seriesCount(), 2);
  EXPECT_EQ(wizard.forceLoopNyquist()->seriesCount(), 2);
  EXPECT_GT(o.forceLoop->measuredMargins.phaseMarginDeg, 0.0);
  for (double c : o.forceLoop->measured.coherence) EXPECT_GE(c, 0.9);
  wizard.resultTabs()->setCurrentIndex(1);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("identificationWizard_forceLoop.png"));

  // Joint: the design's bandwidth and phase margin shown are the closed forms of the ideal PD
  // loop L = (Kp + Kd s) / s^2 with the gains shown.
  ASSERT_TRUE(o.joint);
  const QString joint = wizard.summaryText(QStringLiteral("joint"));
  const double kp = numberAfter(joint, QStringLiteral("Kp"));
  const double kd = numberAfter(joint, QStringLiteral("Kd"));
  ASSERT_GT(kp, 0.0);
  ASSERT_GT(kd, 0.0);
  // |T|^2 = 1/2: w^4 - (2 Kp + Kd^2) w^2 - Kp^2 = 0 (with Kp^2 + Kd^2 w^2 on top).
  const double b = 2.0 * kp + kd * kd;
  const double wBandwidth = std::sqrt(0.5 * (b + std::sqrt(b * b + 4.0 * kp * kp)));
  EXPECT_NEAR(numberAfter(joint, QStringLiteral("Hz, design")), wBandwidth / (2.0 * kPi),
              0.002 * wBandwidth / (2.0 * kPi) + 0.01);
  // |L| = 1: w^4 = Kp^2 + Kd^2 w^2; phase margin atan(Kd w / Kp).
  const double wc = std::sqrt(0.5 * (kd * kd + std::sqrt(kd * kd * kd * kd + 4.0 * kp * kp)));
  ASSERT_TRUE(o.joint->designMargins);
  EXPECT_NEAR(o.joint->designMargins->phaseMarginDeg, std::atan(kd * wc / kp) * 180.0 / kPi, 0.5);
  EXPECT_NEAR(o.joint->designMargins->gainCrossoverHz, wc / (2.0 * kPi), 0.01 * wc / (2.0 * kPi));
  // J11: the measured response within 2 dB of the ideal up to 4 Hz.
  EXPECT_LE(numberAfter(joint, QStringLiteral("up to 4 Hz")), 2.0) << joint.toStdString();
  EXPECT_EQ(wizard.jointBode()->seriesCount(), 2);
  EXPECT_EQ(wizard.jointNyquist()->seriesCount(), 2);
  wizard.resultTabs()->setCurrentIndex(2);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("identificationWizard_joint.png"));
  // The page fits a 1366 x 768 screen (its layout did not grow the window).
  EXPECT_LE(wizard.height(), 740);
  EXPECT_LE(wizard.width(), 1366);

  // Save: a parameter set of kind model holding the ARX coefficients.
  ASSERT_TRUE(wizard.saveButton()->isEnabled());
  wizard.saveButton()->click();
  ASSERT_NE(wizard.savedId(), 0) << wizard.saveText().toStdString();
  db::RunDatabase database(rig.databasePath);
  const db::ParameterSet set = database.parameterSet(wizard.savedId());
  EXPECT_EQ(set.kind, db::ParameterSetKind::Model);
  const nlohmann::json content = nlohmann::json::parse(set.content);
  EXPECT_EQ(content["actuator_arx"]["na"].get<int>(), na);
  EXPECT_EQ(content["actuator_arx"]["a"].size(), static_cast<std::size_t>(na));

  // Export: the responses as CSV (one row per point of every curve) and the ARX model as JSON.
  const QString csv = dir.filePath(QStringLiteral("responses.csv"));
  const QString json = dir.filePath(QStringLiteral("arx.json"));
  ASSERT_TRUE(wizard.exportTo(csv, json)) << wizard.saveText().toStdString();
  std::ifstream csvIn(csv.toStdString());
  std::string header;
  std::getline(csvIn, header);
  EXPECT_EQ(header, "response,frequency_hz,magnitude_db,phase_deg,coherence");
  std::size_t rows = 0;
  for (std::string line; std::getline(csvIn, line);) ++rows;
  std::size_t points =
      o.actuator->measured.frequencyHz.size() + o.actuator->identified.frequencyHz.size() +
      o.actuator->linearBlocks.frequencyHz.size() + o.actuator->thesis.frequencyHz.size();
  for (const auto* l : {&*o.forceLoop, &*o.joint}) {
    points +=
        l->measured.frequencyHz.size() + l->model.frequencyHz.size() + l->design.frequencyHz.size();
  }
  EXPECT_EQ(rows, points);
  std::ifstream jsonIn(json.toStdString());
  const nlohmann::json exported = nlohmann::json::parse(jsonIn);
  EXPECT_EQ(exported["actuator_arx"]["b"].size(),
            static_cast<std::size_t>(o.actuator->selection.chosen.model.orders.nb));
}

TEST(IdentificationWizard, NothingChosenOrARigWithoutTheProcedureSaysWhyAndSavesNothing) {
  application();
  QTemporaryDir dir;
  WizardRig rig = simulatedRig(dir);
  {
    IdentificationWizard wizard(rig);
    wizard.show();
    wizard.actuatorBox()->setChecked(false);
    wizard.forceLoopBox()->setChecked(false);
    wizard.jointBox()->setChecked(false);
    wizard.next();
    EXPECT_EQ(wizard.currentId(), IdentificationWizard::SettingsPageId);  // refused
    EXPECT_FALSE(wizard.running());
  }
  rig.backend = "emulator";
  IdentificationWizard wizard(rig);
  wizard.show();
  wizard.next();
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 60000));
  ASSERT_TRUE(wizard.outcome());
  EXPECT_FALSE(wizard.outcome()->completed);
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("simulated rig only")))
      << wizard.runMessage().toStdString();
  EXPECT_FALSE(wizard.button(QWizard::NextButton)->isEnabled());
  db::RunDatabase database(rig.databasePath);
  EXPECT_TRUE(database.parameterSets(database.findOrAddRig("emulator")).empty());
}

}  // namespace
}  // namespace rigbench::app
