#include "widgets/rigStatusPanel.h"

#include <cmath>
#include <limits>

#include <QFormLayout>
#include <QGridLayout>
#include <QLabel>
#include <QProgressBar>
#include <QVBoxLayout>

#include "widgets/readableSpinBox.h"

namespace rigbench::widgets {

namespace {

const char* const kNames[RigStatusPanel::kChannels] = {
    "Angle \u03b3",     "Velocity \u03b3'", "Tracking error \u03b3d \u2212 \u03b3",
    "Force 1 (sensed)", "Force 2 (sensed)", "Force command 1",
    "Force command 2",  "Stroke 1 (LVDT)",  "Stroke 2 (LVDT)",
    "Valve current 1",  "Valve current 2"};

QString shown(double v) { return ReadableSpinBox::readable(v); }

void colour(QLabel* label, bool ok) {
  label->setStyleSheet(ok ? QString() : QStringLiteral("QLabel { color: #b00000; }"));
}

}  // namespace

RigStatusPanel::RigStatusPanel(QWidget* parent) : QWidget(parent) {
  auto* top = new QVBoxLayout(this);
  auto* grid = new QGridLayout;
  grid->addWidget(new QLabel(QStringLiteral("<b>Channel</b>")), 0, 0);
  grid->addWidget(new QLabel(QStringLiteral("<b>Now</b>")), 0, 1);
  grid->addWidget(new QLabel(QStringLiteral("<b>Supervisor limit</b>")), 0, 2);
  grid->addWidget(new QLabel(QStringLiteral("<b>Used</b>")), 0, 3);
  const QString units[kChannels] = {
      QStringLiteral("rad"), QStringLiteral("rad/s"), QStringLiteral("rad"), QStringLiteral("N"),
      QStringLiteral("N"),   QStringLiteral("N"),     QStringLiteral("N"),   QStringLiteral("mm"),
      QStringLiteral("mm"),  QStringLiteral("A"),     QStringLiteral("A")};
  for (int c = 0; c < kChannels; ++c) {
    Row& r = rows_[c];
    r.unit = units[c];
    r.scale = (c == Stroke1 || c == Stroke2) ? 1e3 : 1.0;
    r.value = new QLabel(QStringLiteral("\u2014"));
    r.value->setAlignment(Qt::AlignRight | Qt::AlignVCenter);
    r.value->setMinimumWidth(90);
    r.limit = new QLabel(QStringLiteral("\u2014"));
    r.used = new QProgressBar;
    r.used->setRange(0, 100);
    r.used->setValue(0);
    r.used->setMaximumWidth(90);
    r.used->setFormat(QStringLiteral("%p %"));
    grid->addWidget(new QLabel(QString::fromUtf8(kNames[c])), c + 1, 0);
    grid->addWidget(r.value, c + 1, 1);
    grid->addWidget(r.limit, c + 1, 2);
    grid->addWidget(r.used, c + 1, 3);
  }
  top->addLayout(grid);
  auto* form = new QFormLayout;
  stale_ = new QLabel(QStringLiteral("\u2014 (no run)"));
  stale_->setWordWrap(true);
  stale_->setToolTip(
      QStringLiteral("Ticks whose sensor frame was not fresh (none arrived, or the previous one "
                     "again): nothing was commanded, and the run records them as gaps (empty "
                     "values), not as zeros."));
  form->addRow(QStringLiteral("No fresh frame"), stale_);
  realtime_ = new QLabel(QStringLiteral("\u2014 (no run)"));
  realtime_->setWordWrap(true);
  link_ = new QLabel(QStringLiteral("\u2014 (no run)"));
  link_->setWordWrap(true);
  form->addRow(QStringLiteral("Real-time priority"), realtime_);
  form->addRow(QStringLiteral("Link"), link_);
  top->addLayout(form);
  top->addStretch(1);
  setLimits(hw::SupervisorLimits{});
}

void RigStatusPanel::setLimits(const hw::SupervisorLimits& l) {
  const auto band = [this](Channel c, double low, double high) {
    Row& r = rows_[c];
    r.low = low * r.scale;
    r.high = high * r.scale;
    QString text;
    if (low == high) {
      text = QStringLiteral("\u2014");
    } else if (low == -high) {
      text = QStringLiteral("\u00b1") + shown(r.high) + QLatin1Char(' ') + r.unit;
    } else {
      text = shown(r.low) + QStringLiteral(" \u2026 ") + shown(r.high) + QLatin1Char(' ') + r.unit;
    }
    r.limit->setText(text);
    r.used->setVisible(low != high);  // no limit: nothing to use up
  };
  band(Angle, l.minAngle, l.maxAngle);
  band(Velocity, -l.maxVelocity, l.maxVelocity);
  band(TrackingError, 0.0, 0.0);
  for (Channel c : {Force1, Force2, Command1, Command2}) band(c, -l.maxForce, l.maxForce);
  band(Stroke1, l.minLvdt, l.maxLvdt);
  band(Stroke2, l.minLvdt, l.maxLvdt);
  band(Current1, -l.maxValveCurrent, l.maxValveCurrent);
  band(Current2, -l.maxValveCurrent, l.maxValveCurrent);
  stale_->setText(QStringLiteral("0 ticks"));
  colour(stale_, true);
}

void RigStatusPanel::setValue(Channel c, double si) {
  Row& r = rows_[c];
  if (!std::isfinite(si)) {
    r.value->setText(QStringLiteral("\u2014"));
    r.hasFraction = false;
    r.used->setValue(0);
    return;
  }
  const double v = si * r.scale;
  r.value->setText(shown(v) + QLatin1Char(' ') + r.unit);
  r.hasFraction = r.low != r.high;
  if (!r.hasFraction) return;
  // The share of the way from the band's centre to the edge the value is on.
  const double centre = 0.5 * (r.low + r.high);
  const double edge = v >= centre ? r.high : r.low;
  r.fraction = std::abs(v - centre) / std::abs(edge - centre);
  r.used->setValue(static_cast<int>(std::lround(std::min(r.fraction, 1.0) * 100.0)));
  colour(r.value, r.fraction < 0.9);
}

void RigStatusPanel::showSample(const hw::TelemetrySample& s) {
  const std::uint64_t ticks = s.tick + 1;
  QString stale = QStringLiteral("%1 of %2 ticks").arg(s.staleTicks).arg(ticks);
  if (s.staleTicks > 0) {
    stale += QStringLiteral(" (%1 %)").arg(
        shown(100.0 * static_cast<double>(s.staleTicks) / static_cast<double>(ticks)));
  }
  stale_->setText(stale);
  colour(stale_, s.staleTicks == 0);
  if (!s.fresh) return;  // nothing measured at this tick: keep the last readouts
  setValue(Angle, s.angle);
  setValue(Velocity, s.velocity);
  setValue(TrackingError, s.desiredAngle - s.angle);
  setValue(Force1, s.sensedForce[0]);
  setValue(Force2, s.sensedForce[1]);
  setValue(Command1, s.forceCommand[0]);
  setValue(Command2, s.forceCommand[1]);
  setValue(Stroke1, s.lvdt[0]);
  setValue(Stroke2, s.lvdt[1]);
  setValue(Current1, s.valveCurrent[0]);
  setValue(Current2, s.valveCurrent[1]);
}

void RigStatusPanel::setRealtime(const QString& text, bool ok) {
  realtime_->setText(text);
  colour(realtime_, ok);
}

void RigStatusPanel::setLink(const QString& text, bool ok) {
  link_->setText(text);
  colour(link_, ok);
}

QString RigStatusPanel::valueText(Channel c) const { return rows_[c].value->text(); }
QString RigStatusPanel::limitText(Channel c) const { return rows_[c].limit->text(); }
double RigStatusPanel::usedFraction(Channel c) const {
  return rows_[c].hasFraction ? rows_[c].fraction : std::numeric_limits<double>::quiet_NaN();
}
QString RigStatusPanel::staleText() const { return stale_->text(); }
QString RigStatusPanel::realtimeText() const { return realtime_->text(); }
QString RigStatusPanel::linkText() const { return link_->text(); }

}  // namespace rigbench::widgets
