// Bookmarks and keyframes: the current pose bookmarked with a note (a finding, a landmark),
// listed, jumped to and deleted; the walk-through's keyframes (the rendering library's) added at
// the current arc length with a turn (yaw, pitch, roll) or a look toward the current focal
// point, moved to the current arc length, deleted, and previewed. Both are saved with the run
// (bookmarks.json, path-keyframes.json).
#ifndef lumenViewerBookmarks_h
#define lumenViewerBookmarks_h

#include "lumenBookmarks.h"
#include "lumenWalkThrough.h"

#include <QWidget>

class QDoubleSpinBox;
class QListWidget;

namespace lumen
{
namespace viewer
{

class BookmarksPanel : public QWidget
{
  Q_OBJECT
public:
  explicit BookmarksPanel(QWidget* parent = nullptr);

  void SetBookmarks(const std::vector<rendering::Bookmark>& bookmarks);
  const std::vector<rendering::Bookmark>& GetBookmarks() const { return this->Bookmarks; }
  void AddBookmark(const rendering::Bookmark& bookmark);

  void SetKeyframes(const std::vector<rendering::Keyframe>& keyframes);
  const std::vector<rendering::Keyframe>& GetKeyframes() const { return this->Keyframes; }
  /// Inserts a keyframe at `arcLength` with the panel's yaw, pitch and roll (kept in order of
  /// arc length; one already there is replaced).
  void AddKeyframe(double arcLength);

signals:
  /// The user asked to bookmark the current pose (the window supplies it).
  void BookmarkRequested();
  void GoToBookmark(int index);
  /// The user asked for a keyframe at the current arc length.
  void KeyframeRequested();
  /// The selected keyframe should move to the current arc length.
  void MoveKeyframeRequested(int index);
  void KeyframesChanged();
  void BookmarksChanged();
  /// Play the walk-through from just before the first keyframe.
  void PreviewRequested();

public:
  /// Moves keyframe `index` to `arcLength` (keeps the order).
  void MoveKeyframe(int index, double arcLength);

private:
  void RefreshBookmarks();
  void RefreshKeyframes();

  std::vector<rendering::Bookmark> Bookmarks;
  std::vector<rendering::Keyframe> Keyframes;
  QListWidget* BookmarkList;
  QListWidget* KeyframeList;
  QDoubleSpinBox* Yaw;
  QDoubleSpinBox* Pitch;
  QDoubleSpinBox* Roll;
};

} // namespace viewer
} // namespace lumen

#endif
