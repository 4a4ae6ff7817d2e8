#include <cmath>
#include <cstdlib>
#include <set>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QByteArray>
#include <QFile>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>
#include <QRegularExpression>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QXmlStreamReader>

#include "widgets/figureRenderer.h"
#include "widgets/plotStyle.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;

/// A tracking experiment as the reproduction report plots it: desired vs actual angle, and the
/// tracking error in a second panel.
FigureSpec trackingFigure() {
  FigureSpec figure;
  figure.title = "PD tracking of the standard trajectory";
  figure.xLabel = "time [s]";
  figure.yLabel = "angle [rad]";
  FigureSeries desired{"desired", {}, {}, FigureSeries::Style::Dashed};
  FigureSeries actual{"actual", {}, {}, FigureSeries::Style::Line};
  FigurePanel error{"error [mrad]", {{"error", {}, {}, FigureSeries::Style::Line}}, {}};
  for (int i = 0; i <= 2000; ++i) {
    const double t = i * 1e-3;
    const double want = 0.5 * std::sin(2.0 * std::acos(-1.0) * 0.5 * t);
    const double got = 0.5 * std::sin(2.0 * std::acos(-1.0) * 0.5 * (t - 0.02));
    desired.x.push_back(t);
    desired.y.push_back(want);
    actual.x.push_back(t);
    actual.y.push_back(got);
    error.series[0].x.push_back(t);
    error.series[0].y.push_back(1e3 * (want - got));
  }
  figure.series = {desired, actual};
  figure.panels = {error};
  return figure;
}

QByteArray readAll(const std::string& path) {
  QFile file(QString::fromStdString(path));
  EXPECT_TRUE(file.open(QIODevice::ReadOnly)) << path;
  return file.readAll();
}

class FigureRenderer : public ::testing::Test {
 protected:
  void SetUp() override {
    test::application();
    ASSERT_TRUE(dir_.isValid());
  }
  std::string path(const char* file) const {
    return dir_.filePath(QLatin1String(file)).toStdString();
  }
  QTemporaryDir dir_;
};

TEST_F(FigureRenderer, PngHasTheMagicBytesTheAskedSizeAndVisibleContent) {
  const std::string file = test::screenshotPath("figureTracking.png");
  renderFigure(trackingFigure(), file, 900, 600);

  const QByteArray bytes = readAll(file);
  ASSERT_GE(bytes.size(), 8);
  EXPECT_EQ(bytes.left(8), QByteArray("\x89PNG\r\n\x1a\n", 8));
  QImage image;
  ASSERT_TRUE(image.load(QString::fromStdString(file)));
  EXPECT_EQ(image.width(), 900);
  EXPECT_EQ(image.height(), 600);
  std::set<QRgb> colours;
  long nonWhite = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb pixel = image.pixel(x, y);
      colours.insert(pixel);
      nonWhite += (qRed(pixel) < 250 || qGreen(pixel) < 250 || qBlue(pixel) < 250) ? 1 : 0;
    }
  }
  EXPECT_GT(colours.size(), 50U) << "curves, grid, text and anti-aliasing give many colours";
  EXPECT_GT(nonWhite, 900L * 600L / 50) << "at least 2 % of the pixels are drawn";
  EXPECT_LT(nonWhite, 900L * 600L / 2) << "the background is white";
}

TEST_F(FigureRenderer, PngHonoursOtherSizesAndUpperCaseExtensions) {
  renderFigure(trackingFigure(), path("small.PNG"), 400, 300);
  QImage image;
  ASSERT_TRUE(image.load(QString::fromStdString(path("small.PNG")), "PNG"));
  EXPECT_EQ(image.size(), QSize(400, 300));
}

TEST_F(FigureRenderer, SvgIsWellFormedXmlWithAnSvgRoot) {
  const std::string file = path("tracking.svg");
  renderFigure(trackingFigure(), file);
  const QByteArray bytes = readAll(file);
  EXPECT_TRUE(bytes.contains("<svg"));
  QXmlStreamReader xml(bytes);
  QString root;
  while (!xml.atEnd()) {
    xml.readNext();
    if (xml.isStartElement() && root.isEmpty()) {
      root = xml.name().toString();
    }
  }
  EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString();
  EXPECT_EQ(root.toStdString(), "svg");
  EXPECT_TRUE(bytes.contains("angle [rad]")) << "axis titles are text in the SVG";
}

TEST_F(FigureRenderer, SvgRendersBackAtItsSizeWithVisibleContent) {
  const std::string file = path("tracking.svg");
  renderFigure(trackingFigure(), file, 900, 600);
  QSvgRenderer svg(QString::fromStdString(file));
  ASSERT_TRUE(svg.isValid());
  EXPECT_EQ(svg.viewBox(), QRect(0, 0, 900, 600));
  QImage image(900, 600, QImage::Format_ARGB32);
  image.fill(Qt::white);
  {
    QPainter painter(&image);
    svg.render(&painter);
  }
  long nonWhite = 0;
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      const QRgb pixel = image.pixel(x, y);
      nonWhite += (qRed(pixel) < 250 || qGreen(pixel) < 250 || qBlue(pixel) < 250) ? 1 : 0;
    }
  }
  EXPECT_GT(nonWhite, 900L * 600L / 50);
  EXPECT_TRUE(
      image.save(QString::fromStdString(test::screenshotPath("figureTrackingFromSvg.png"))));
}

TEST_F(FigureRenderer, PdfStartsWithThePdfHeaderAndEndsWithEof) {
  const std::string file = path("tracking.pdf");
  renderFigure(trackingFigure(), file);
  const QByteArray bytes = readAll(file);
  EXPECT_TRUE(bytes.startsWith("%PDF-"));
  EXPECT_TRUE(bytes.trimmed().endsWith("%%EOF"));
  EXPECT_GT(bytes.size(), 2000);
  // One page of 900 x 600 px at 96 dpi = 675 x 450 pt.
  const QRegularExpression mediaBox(QStringLiteral("/MediaBox \\[0 0 675(\\.0*)? 450(\\.0*)?\\]"));
  EXPECT_TRUE(mediaBox.match(QString::fromLatin1(bytes.constData(), bytes.size())).hasMatch());
}

TEST_F(FigureRenderer, LogarithmicFrequencyAxisRendersABodeLikeFigure) {
  FigureSpec figure;
  figure.title = "first-order low-pass";
  figure.xLabel = "frequency [rad/s]";
  figure.yLabel = "magnitude [dB]";
  figure.logX = true;
  figure.yRange = AxisRange{-45.0, 5.0};
  FigureSeries magnitude{"1/(s/10 + 1)", {}, {}, FigureSeries::Style::Line};
  FigureSeries samples{"measured", {}, {}, FigureSeries::Style::Dots};
  for (int i = 0; i <= 300; ++i) {
    const double w = std::pow(10.0, -1.0 + 4.0 * i / 300.0);
    magnitude.x.push_back(w);
    magnitude.y.push_back(-10.0 * std::log10(1.0 + (w / 10.0) * (w / 10.0)));
    if (i % 20 == 0) {
      samples.x.push_back(w);
      samples.y.push_back(magnitude.y.back() + 0.5);
    }
  }
  figure.series = {magnitude, samples};
  const std::string file = test::screenshotPath("figureBodeLike.png");
  renderFigure(figure, file, 900, 500);
  QImage image;
  ASSERT_TRUE(image.load(QString::fromStdString(file)));
  EXPECT_EQ(image.size(), QSize(900, 500));
}

TEST_F(FigureRenderer, UnknownExtensionThrowsNamingThePathAndWritesNothing) {
  const std::string file = path("tracking.bmp");
  try {
    renderFigure(trackingFigure(), file);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(file));
    EXPECT_THAT(e.what(), HasSubstr("extension"));
  }
  EXPECT_FALSE(QFile::exists(QString::fromStdString(file)));
  EXPECT_THROW(renderFigure(trackingFigure(), path("noExtension")), std::runtime_error);
}

TEST_F(FigureRenderer, UnwritablePathThrowsNamingThePath) {
  for (const std::string& file :
       {path("missing/dir/plot.png"), path("missing/dir/plot.svg"), path("missing/dir/plot.pdf")}) {
    try {
      renderFigure(trackingFigure(), file);
      FAIL() << "expected std::runtime_error for " << file;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(file));
    }
  }
}

TEST_F(FigureRenderer, BadFiguresAreRefusedNamingTheSeriesAndTheRule) {
  FigureSpec mismatched = trackingFigure();
  mismatched.panels[0].series[0].y.pop_back();
  try {
    renderFigure(mismatched, path("bad.png"));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'error' of panel 1"));
    EXPECT_THAT(e.what(), HasSubstr("2001 x and 2000 y"));
  }

  FigureSpec logAtZero = trackingFigure();
  logAtZero.logX = true;  // t = 0 is not on a log axis
  try {
    renderFigure(logAtZero, path("bad.png"));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'desired'"));
    EXPECT_THAT(e.what(), HasSubstr("x > 0"));
  }

  FigureSpec notFinite = trackingFigure();
  notFinite.series[1].y[7] = std::nan("");
  EXPECT_THROW(renderFigure(notFinite, path("bad.png")), std::invalid_argument);

  FigureSpec inverted = trackingFigure();
  inverted.yRange = AxisRange{1.0, -1.0};
  EXPECT_THROW(renderFigure(inverted, path("bad.png")), std::invalid_argument);

  EXPECT_THROW(renderFigure(trackingFigure(), path("bad.png"), 0, 600), std::invalid_argument);
  EXPECT_THROW(renderFigure(trackingFigure(), path("bad.png"), 900, -1), std::invalid_argument);
  EXPECT_FALSE(QFile::exists(QString::fromStdString(path("bad.png"))));
}

TEST_F(FigureRenderer, EnsureGuiApplicationKeepsTheExistingApplication) {
  QCoreApplication* before = QCoreApplication::instance();
  ensureGuiApplication();
  EXPECT_EQ(QCoreApplication::instance(), before);
}

TEST(EnsureGuiApplication, CreatesAnOffscreenApplicationForACommandLineProgram) {
  // "threadsafe" re-executes this test alone in a fresh process: no QApplication exists there.
  ::testing::GTEST_FLAG(death_test_style) = "threadsafe";
  const std::string file = test::screenshotPath("figureFromCommandLine.png");
  EXPECT_EXIT(
      {
        qunsetenv("QT_QPA_PLATFORM");
        qunsetenv("DISPLAY");
        if (QCoreApplication::instance() != nullptr) std::_Exit(2);
        QFile::remove(QString::fromStdString(file));
        renderFigure(trackingFigure(), file);
        const bool offscreen = QGuiApplication::platformName() == QLatin1String("offscreen");
        std::_Exit(offscreen && QFile::exists(QString::fromStdString(file)) ? 0 : 3);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(VectorSeriesData, ReadsTheCallersVectorsInPlaceAndBoundsTheFiniteSamples) {
  std::vector<double> x{1.0, 2.0, 3.0, 4.0};
  std::vector<double> y{-1.0, 5.0, std::nan(""), 2.0};
  detail::VectorSeriesData data(x, y);
  ASSERT_EQ(data.size(), 4U);
  x[1] = 2.5;  // no copy: the adapter sees the change
  EXPECT_DOUBLE_EQ(data.sample(1).x(), 2.5);
  const QRectF box = data.boundingRect();
  EXPECT_DOUBLE_EQ(box.left(), 1.0);
  EXPECT_DOUBLE_EQ(box.right(), 4.0);
  EXPECT_DOUBLE_EQ(box.top(), -1.0);
  EXPECT_DOUBLE_EQ(box.bottom(), 5.0);
}

}  // namespace
}  // namespace rigbench::widgets
