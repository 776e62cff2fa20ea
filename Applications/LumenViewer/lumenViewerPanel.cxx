#include "lumenViewerPanel.h"

#include "lumenError.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include <cmath>

namespace lumen
{
namespace viewer
{

using pipeline::Stage;

namespace
{

QDoubleSpinBox* Spin(double minimum, double maximum, double step, int decimals, const char* name)
{
  auto* spin = new QDoubleSpinBox;
  spin->setRange(minimum, maximum);
  spin->setSingleStep(step);
  spin->setDecimals(decimals);
  spin->setObjectName(name);
  spin->setKeyboardTracking(false);
  return spin;
}

QSpinBox* IntSpin(int minimum, int maximum, const char* name)
{
  auto* spin = new QSpinBox;
  spin->setRange(minimum, maximum);
  spin->setObjectName(name);
  spin->setKeyboardTracking(false);
  return spin;
}

QString Point(const std::optional<std::array<double, 3>>& p)
{
  if (!p)
  {
    return "automatic";
  }
  return QString("%1, %2, %3")
    .arg((*p)[0], 0, 'f', 1)
    .arg((*p)[1], 0, 'f', 1)
    .arg((*p)[2], 0, 'f', 1);
}

} // namespace

PipelinePanel::PipelinePanel(QWidget* parent)
  : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(this->BuildSegmentation());
  layout->addWidget(this->BuildSurface());
  layout->addWidget(this->BuildPath());
  layout->addWidget(this->BuildTexture());
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(this->RunButton("Run all", Stage::Source));
  this->CancelButton = new QPushButton("Cancel");
  this->CancelButton->setObjectName("cancel");
  this->CancelButton->setEnabled(false);
  connect(this->CancelButton, &QPushButton::clicked, this, &PipelinePanel::CancelRequested);
  buttons->addWidget(this->CancelButton);
  layout->addLayout(buttons);
  layout->addStretch(1);
  this->SetParameters(this->Parameters);
}

QPushButton* PipelinePanel::RunButton(const QString& text, Stage stage)
{
  auto* button = new QPushButton(text);
  button->setObjectName(QString("run-") + pipeline::StageName(stage));
  button->setToolTip(
    QString("Run the pipeline from the %1 stage on").arg(pipeline::StageName(stage)));
  connect(button, &QPushButton::clicked, this,
    [this, stage] { emit this->RunRequested(static_cast<int>(stage)); });
  this->RunButtons.push_back(button);
  return button;
}

QWidget* PipelinePanel::BuildSegmentation()
{
  auto* box = new QGroupBox("Segmentation (level set)");
  auto* form = new QFormLayout(box);
  this->Mode = new QComboBox;
  this->Mode->setObjectName("mode");
  this->Mode->addItems({ "edge", "threshold", "cluster" });
  this->Mode->setToolTip("Speed image: edges (geodesic active contour), an HU band, or k-means");
  form->addRow("Speed", this->Mode);
  this->Organ = new QComboBox;
  this->Organ->setObjectName("organ");
  this->Organ->addItem("(none)");
  for (const std::string& name : pipeline::OrganNames())
  {
    this->Organ->addItem(QString::fromStdString(name));
  }
  this->Organ->setToolTip("The organ's parameter set: speed mode, HU bands, curvature, "
                          "iterations, ROI margin, leak bound, plane spacing, clearance");
  form->addRow("Organ", this->Organ);
  connect(this->Organ, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
    [this](int index)
    {
      if (this->Updating || index <= 0)
      {
        return;
      }
      pipeline::ApplyOrgan(this->Parameters, this->Organ->currentText().toStdString());
      this->SetParameters(this->Parameters);
      emit this->ParametersChanged();
    });
  this->Preset = new QComboBox;
  this->Preset->setObjectName("preset");
  this->Preset->addItem("(custom)");
  for (const std::string& name : segmentation::SegmentationParameters::PresetNames())
  {
    this->Preset->addItem(QString::fromStdString(name));
  }
  form->addRow("Preset", this->Preset);
  this->Propagation = Spin(-100, 100, 0.1, 2, "propagation");
  this->Propagation->setToolTip("Balloon force: how hard the bubbles push outwards");
  form->addRow("Balloon", this->Propagation);
  this->Curvature = Spin(0, 100, 0.05, 2, "curvature");
  form->addRow("Curvature", this->Curvature);
  this->Advection = Spin(0, 100, 0.5, 2, "advection");
  form->addRow("Advection", this->Advection);
  this->Lower = Spin(-5000, 5000, 10, 0, "lower");
  form->addRow("Lower (HU)", this->Lower);
  this->Upper = Spin(-5000, 5000, 10, 0, "upper");
  form->addRow("Upper (HU)", this->Upper);
  this->Iterations = IntSpin(1, 100000, "iterations");
  form->addRow("Iterations", this->Iterations);
  this->RoiMargin = Spin(0, 1000, 5, 1, "roi_margin");
  form->addRow("ROI margin (mm)", this->RoiMargin);
  this->JoinGap = Spin(0, 100, 5, 1, "join_gap_mm");
  this->JoinGap->setToolTip("Widest gap (mm) a second front may cross to join pieces the seeds "
                            "lie in (region speeds; 0: off)");
  form->addRow("Join gaps (mm)", this->JoinGap);
  this->SeedRadius = Spin(0.1, 100, 0.5, 1, "seed_radius");
  this->SeedRadius->setValue(3.0);
  form->addRow("Seed radius (mm)", this->SeedRadius);
  this->SeedsLabel = new QLabel;
  this->SeedsLabel->setObjectName("seeds");
  this->SeedsLabel->setWordWrap(true);
  auto* clear = new QPushButton("Clear");
  connect(clear, &QPushButton::clicked, this, &PipelinePanel::ClearSeeds);
  auto* seedsRow = new QHBoxLayout;
  seedsRow->addWidget(this->SeedsLabel, 1);
  seedsRow->addWidget(clear);
  form->addRow("Seeds", seedsRow);
  this->Pick = new QComboBox;
  this->Pick->setObjectName("pick");
  this->Pick->addItems(
    { "move the endoscope", "add a seed", "set the path start", "set the path end" });
  this->Pick->setToolTip("What a click in a slice view does");
  form->addRow("Slice click", this->Pick);
  this->SpeedPreview = new QCheckBox("Show the speed image on the slices");
  this->SpeedPreview->setObjectName("speed_preview");
  connect(this->SpeedPreview, &QCheckBox::toggled, this, &PipelinePanel::SpeedPreviewRequested);
  form->addRow(this->SpeedPreview);
  form->addRow(this->RunButton("Run from segmentation", Stage::Segmentation));

  for (QDoubleSpinBox* spin : { this->Propagation, this->Curvature, this->Advection, this->Lower,
         this->Upper, this->RoiMargin, this->JoinGap })
  {
    connect(
      spin, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, &PipelinePanel::Changed);
  }
  connect(
    this->Iterations, QOverload<int>::of(&QSpinBox::valueChanged), this, &PipelinePanel::Changed);
  connect(this->Mode, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
    [this]
    {
      if (!this->Updating)
      {
        this->Parameters.SegmentationModeChosen = true;
        this->Changed();
      }
    });
  connect(this->Preset, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
    [this](int index)
    {
      if (this->Updating || index <= 0)
      {
        return;
      }
      this->Parameters.Segmentation.ApplyPreset(this->Preset->currentText().toStdString());
      this->SetParameters(this->Parameters);
      emit this->ParametersChanged();
    });
  return box;
}

QWidget* PipelinePanel::BuildSurface()
{
  auto* box = new QGroupBox("Surface");
  auto* form = new QFormLayout(box);
  this->Smoothing = IntSpin(0, 500, "smoothing");
  form->addRow("Smoothing iterations", this->Smoothing);
  this->PassBand = Spin(0.001, 2, 0.01, 3, "pass_band");
  form->addRow("Pass band", this->PassBand);
  this->ModelTriangles = IntSpin(0, 10000000, "decimated_triangles");
  form->addRow("Model-view triangles", this->ModelTriangles);
  form->addRow(this->RunButton("Run from surface", Stage::Surface));
  connect(
    this->Smoothing, QOverload<int>::of(&QSpinBox::valueChanged), this, &PipelinePanel::Changed);
  connect(this->ModelTriangles, QOverload<int>::of(&QSpinBox::valueChanged), this,
    &PipelinePanel::Changed);
  connect(this->PassBand, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
    &PipelinePanel::Changed);
  return box;
}

QWidget* PipelinePanel::BuildPath()
{
  auto* box = new QGroupBox("Path (walk-through)");
  auto* form = new QFormLayout(box);
  this->PlaneSpacing = Spin(0.01, 1000, 0.5, 2, "plane_spacing");
  form->addRow("Plane spacing (mm)", this->PlaneSpacing);
  this->Clearance = Spin(0, 1, 0.05, 2, "clearance");
  this->Clearance->setToolTip(
    "Clearance from the wall every sample needs, as a fraction of the local radius");
  form->addRow("Clearance ratio", this->Clearance);
  this->Step = Spin(0.001, 1000, 0.5, 3, "step");
  form->addRow("Sample step (mm)", this->Step);
  this->EndsLabel = new QLabel;
  this->EndsLabel->setObjectName("ends");
  this->EndsLabel->setWordWrap(true);
  auto* automatic = new QPushButton("Automatic");
  connect(automatic, &QPushButton::clicked, this,
    [this]
    {
      this->Parameters.Path.Start.reset();
      this->Parameters.Path.End.reset();
      this->UpdateLabels();
      emit this->ParametersChanged();
    });
  auto* endsRow = new QHBoxLayout;
  endsRow->addWidget(this->EndsLabel, 1);
  endsRow->addWidget(automatic);
  form->addRow("Ends", endsRow);
  form->addRow(this->RunButton("Run from path", Stage::Path));
  for (QDoubleSpinBox* spin : { this->PlaneSpacing, this->Clearance, this->Step })
  {
    connect(
      spin, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, &PipelinePanel::Changed);
  }
  return box;
}

QWidget* PipelinePanel::BuildTexture()
{
  auto* box = new QGroupBox("Lapped texture");
  auto* form = new QFormLayout(box);
  this->TextureEnabled = new QCheckBox("Lap the mucosa texture over the surface");
  this->TextureEnabled->setObjectName("texture_enabled");
  form->addRow(this->TextureEnabled);
  this->PatchSize = Spin(0.01, 1000, 1, 1, "patch_size");
  form->addRow("Patch size (mm)", this->PatchSize);
  form->addRow(this->RunButton("Run from texture", Stage::Texture));
  connect(this->TextureEnabled, &QCheckBox::toggled, this, &PipelinePanel::Changed);
  connect(this->PatchSize, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
    &PipelinePanel::Changed);
  return box;
}

void PipelinePanel::SetParameters(const pipeline::RunParameters& parameters)
{
  this->Updating = true;
  this->Parameters = parameters;
  const auto& s = parameters.Segmentation;
  this->Mode->setCurrentText(QString::fromStdString(s.Mode));
  this->Preset->setCurrentIndex(0);
  this->Organ->setCurrentIndex(0);
  this->Propagation->setValue(s.Propagation);
  this->Curvature->setValue(s.Curvature);
  this->Advection->setValue(s.Advection);
  this->Lower->setValue(s.ThresholdLower);
  this->Upper->setValue(s.ThresholdUpper);
  this->Iterations->setValue(s.Iterations);
  this->RoiMargin->setValue(s.RoiMargin);
  this->JoinGap->setValue(s.JoinGapMm);
  this->Smoothing->setValue(parameters.Surface.SmoothingIterations);
  this->PassBand->setValue(parameters.Surface.PassBand);
  this->ModelTriangles->setValue(parameters.Surface.DecimatedTriangles);
  this->PlaneSpacing->setValue(parameters.Path.PlaneSpacing);
  this->Clearance->setValue(parameters.Path.MinimumClearanceRatio);
  this->Step->setValue(parameters.Path.Step);
  this->TextureEnabled->setChecked(parameters.Texture.Enabled);
  this->PatchSize->setValue(parameters.Texture.PatchSize);
  this->Updating = false;
  this->UpdateLabels();
}

void PipelinePanel::Changed()
{
  if (this->Updating)
  {
    return;
  }
  auto& s = this->Parameters.Segmentation;
  s.Mode = this->Mode->currentText().toStdString();
  s.Propagation = this->Propagation->value();
  s.Curvature = this->Curvature->value();
  s.Advection = this->Advection->value();
  s.ThresholdLower = this->Lower->value();
  s.ThresholdUpper = this->Upper->value();
  s.Iterations = this->Iterations->value();
  s.RoiMargin = this->RoiMargin->value();
  s.JoinGapMm = this->JoinGap->value();
  this->Parameters.Surface.SmoothingIterations = this->Smoothing->value();
  this->Parameters.Surface.PassBand = this->PassBand->value();
  this->Parameters.Surface.DecimatedTriangles = this->ModelTriangles->value();
  this->Parameters.Path.PlaneSpacing = this->PlaneSpacing->value();
  this->Parameters.Path.MinimumClearanceRatio = this->Clearance->value();
  this->Parameters.Path.Step = this->Step->value();
  this->Parameters.Texture.Enabled = this->TextureEnabled->isChecked();
  this->Parameters.Texture.PatchSize = this->PatchSize->value();
  emit this->ParametersChanged();
}

void PipelinePanel::UpdateLabels()
{
  const auto& seeds = this->Parameters.Segmentation.Seeds;
  QString text = seeds.empty()
    ? QString("none (the phantom brings its own)")
    : QString("%1 seed%2").arg(seeds.size()).arg(seeds.size() == 1 ? "" : "s");
  if (!seeds.empty())
  {
    const auto& last = seeds.back();
    text += QString(", last at %1 r %2 mm").arg(Point(last.Point)).arg(last.Radius, 0, 'f', 1);
  }
  this->SeedsLabel->setText(text);
  this->EndsLabel->setText(QString("start %1 · end %2")
                             .arg(Point(this->Parameters.Path.Start))
                             .arg(Point(this->Parameters.Path.End)));
}

PickMode PipelinePanel::GetPickMode() const
{
  return static_cast<PickMode>(this->Pick->currentIndex());
}

void PipelinePanel::SetPickMode(PickMode mode)
{
  this->Pick->setCurrentIndex(static_cast<int>(mode));
}

void PipelinePanel::PlacePoint(const std::array<double, 3>& point)
{
  switch (this->GetPickMode())
  {
    case PickMode::Navigate:
      return;
    case PickMode::Seed:
      this->Parameters.Segmentation.Seeds.push_back({ point, this->SeedRadius->value() });
      break;
    case PickMode::Start:
      this->Parameters.Path.Start = point;
      break;
    case PickMode::End:
      this->Parameters.Path.End = point;
      break;
  }
  this->UpdateLabels();
  emit this->ParametersChanged();
}

void PipelinePanel::ClearSeeds()
{
  this->Parameters.Segmentation.Seeds.clear();
  this->UpdateLabels();
  emit this->ParametersChanged();
}

void PipelinePanel::SetRunning(bool running)
{
  for (QPushButton* button : this->RunButtons)
  {
    button->setEnabled(!running);
  }
  this->CancelButton->setEnabled(running);
}

} // namespace viewer
} // namespace lumen
