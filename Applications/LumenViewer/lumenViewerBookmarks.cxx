#include "lumenViewerBookmarks.h"

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>

#include <algorithm>

namespace lumen
{
namespace viewer
{

namespace
{
QDoubleSpinBox* Angle(const char* name)
{
  auto* spin = new QDoubleSpinBox;
  spin->setRange(-180.0, 180.0);
  spin->setSingleStep(5.0);
  spin->setDecimals(1);
  spin->setSuffix(" °");
  spin->setObjectName(name);
  return spin;
}
} // namespace

BookmarksPanel::BookmarksPanel(QWidget* parent)
  : QWidget(parent)
{
  auto* layout = new QVBoxLayout(this);
  auto* marks = new QGroupBox("Bookmarks");
  auto* marksLayout = new QVBoxLayout(marks);
  this->BookmarkList = new QListWidget;
  this->BookmarkList->setObjectName("bookmarks");
  marksLayout->addWidget(this->BookmarkList);
  auto* marksButtons = new QHBoxLayout;
  auto* add = new QPushButton("Bookmark");
  add->setToolTip("Bookmark the endoscope's pose with a note");
  auto* go = new QPushButton("Go to");
  auto* remove = new QPushButton("Delete");
  marksButtons->addWidget(add);
  marksButtons->addWidget(go);
  marksButtons->addWidget(remove);
  marksLayout->addLayout(marksButtons);
  layout->addWidget(marks);
  connect(add, &QPushButton::clicked, this, &BookmarksPanel::BookmarkRequested);
  connect(go, &QPushButton::clicked, this,
    [this]
    {
      if (this->BookmarkList->currentRow() >= 0)
      {
        emit this->GoToBookmark(this->BookmarkList->currentRow());
      }
    });
  connect(this->BookmarkList, &QListWidget::itemDoubleClicked, this,
    [this] { emit this->GoToBookmark(this->BookmarkList->currentRow()); });
  connect(remove, &QPushButton::clicked, this,
    [this]
    {
      const int row = this->BookmarkList->currentRow();
      if (row >= 0 && row < static_cast<int>(this->Bookmarks.size()))
      {
        this->Bookmarks.erase(this->Bookmarks.begin() + row);
        this->RefreshBookmarks();
        emit this->BookmarksChanged();
      }
    });

  auto* keys = new QGroupBox("Walk-through keyframes");
  auto* keysLayout = new QVBoxLayout(keys);
  this->KeyframeList = new QListWidget;
  this->KeyframeList->setObjectName("keyframes");
  keysLayout->addWidget(this->KeyframeList);
  auto* angles = new QFormLayout;
  this->Yaw = Angle("yaw");
  this->Pitch = Angle("pitch");
  this->Roll = Angle("roll");
  angles->addRow("Yaw (left)", this->Yaw);
  angles->addRow("Pitch (up)", this->Pitch);
  angles->addRow("Roll", this->Roll);
  keysLayout->addLayout(angles);
  auto* keyButtons = new QHBoxLayout;
  auto* addKey = new QPushButton("Add here");
  auto* moveKey = new QPushButton("Move here");
  auto* removeKey = new QPushButton("Delete");
  auto* preview = new QPushButton("Preview");
  for (QPushButton* b : { addKey, moveKey, removeKey, preview })
  {
    keyButtons->addWidget(b);
  }
  keysLayout->addLayout(keyButtons);
  layout->addWidget(keys);
  layout->addStretch(1);
  connect(addKey, &QPushButton::clicked, this, &BookmarksPanel::KeyframeRequested);
  connect(moveKey, &QPushButton::clicked, this,
    [this]
    {
      if (this->KeyframeList->currentRow() >= 0)
      {
        emit this->MoveKeyframeRequested(this->KeyframeList->currentRow());
      }
    });
  connect(removeKey, &QPushButton::clicked, this,
    [this]
    {
      const int row = this->KeyframeList->currentRow();
      if (row >= 0 && row < static_cast<int>(this->Keyframes.size()))
      {
        this->Keyframes.erase(this->Keyframes.begin() + row);
        this->RefreshKeyframes();
        emit this->KeyframesChanged();
      }
    });
  connect(preview, &QPushButton::clicked, this, &BookmarksPanel::PreviewRequested);
}

void BookmarksPanel::SetBookmarks(const std::vector<rendering::Bookmark>& bookmarks)
{
  this->Bookmarks = bookmarks;
  this->RefreshBookmarks();
}

void BookmarksPanel::AddBookmark(const rendering::Bookmark& bookmark)
{
  this->Bookmarks.push_back(bookmark);
  this->RefreshBookmarks();
  this->BookmarkList->setCurrentRow(static_cast<int>(this->Bookmarks.size()) - 1);
  emit this->BookmarksChanged();
}

void BookmarksPanel::RefreshBookmarks()
{
  this->BookmarkList->clear();
  for (const rendering::Bookmark& b : this->Bookmarks)
  {
    const Eigen::Vector3d& p = b.Pose.Position;
    QString text = QString::fromStdString(b.Note.empty() ? "(no note)" : b.Note);
    text += QString("  —  <%1, %2, %3> mm")
              .arg(p.x(), 0, 'f', 1)
              .arg(p.y(), 0, 'f', 1)
              .arg(p.z(), 0, 'f', 1);
    if (b.ArcLength >= 0)
    {
      text += QString(", arc %1 mm").arg(b.ArcLength, 0, 'f', 1);
    }
    this->BookmarkList->addItem(text);
  }
}

void BookmarksPanel::SetKeyframes(const std::vector<rendering::Keyframe>& keyframes)
{
  this->Keyframes = keyframes;
  this->RefreshKeyframes();
}

void BookmarksPanel::AddKeyframe(double arcLength)
{
  rendering::Keyframe key;
  key.ArcLength = arcLength;
  key.Yaw = this->Yaw->value();
  key.Pitch = this->Pitch->value();
  key.Roll = this->Roll->value();
  auto at = std::find_if(this->Keyframes.begin(), this->Keyframes.end(),
    [&](const rendering::Keyframe& k) { return k.ArcLength >= arcLength - 1e-9; });
  if (at != this->Keyframes.end() && std::abs(at->ArcLength - arcLength) < 1e-9)
  {
    *at = key;
  }
  else
  {
    this->Keyframes.insert(at, key);
  }
  this->RefreshKeyframes();
  emit this->KeyframesChanged();
}

void BookmarksPanel::MoveKeyframe(int index, double arcLength)
{
  if (index < 0 || index >= static_cast<int>(this->Keyframes.size()))
  {
    return;
  }
  rendering::Keyframe key = this->Keyframes[static_cast<size_t>(index)];
  this->Keyframes.erase(this->Keyframes.begin() + index);
  key.ArcLength = arcLength;
  auto at = std::find_if(this->Keyframes.begin(), this->Keyframes.end(),
    [&](const rendering::Keyframe& k) { return k.ArcLength > arcLength; });
  this->Keyframes.insert(at, key);
  this->RefreshKeyframes();
  emit this->KeyframesChanged();
}

void BookmarksPanel::RefreshKeyframes()
{
  this->KeyframeList->clear();
  for (const rendering::Keyframe& k : this->Keyframes)
  {
    QString text = QString("%1 mm: ").arg(k.ArcLength, 0, 'f', 1);
    if (k.LookAt)
    {
      text += QString("look at <%1, %2, %3>")
                .arg((*k.LookAt)[0], 0, 'f', 1)
                .arg((*k.LookAt)[1], 0, 'f', 1)
                .arg((*k.LookAt)[2], 0, 'f', 1);
    }
    else
    {
      text += QString("yaw %1°, pitch %2°, roll %3°").arg(k.Yaw).arg(k.Pitch).arg(k.Roll);
    }
    this->KeyframeList->addItem(text);
  }
}

} // namespace viewer
} // namespace lumen
