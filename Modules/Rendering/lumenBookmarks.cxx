#include "lumenBookmarks.h"

#include "lumenError.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace lumen
{
namespace rendering
{

namespace
{

std::string KeyOf(size_t index, const char* key)
{
  return "bookmarks[" + std::to_string(index) + "]" + (*key ? std::string(".") + key : "");
}

[[noreturn]] void Fail(
  const std::string& key, const std::string& reason, const std::string& context)
{
  throw ParameterError(key, context.empty() ? reason : reason + " (in '" + context + "')");
}

Eigen::Vector3d VectorAt(
  const Json& object, const char* key, size_t index, const std::string& context)
{
  if (!object.contains(key))
  {
    Fail(KeyOf(index, key), "is required", context);
  }
  const Json& value = object.at(key);
  if (!value.is_array() || value.size() != 3 ||
    !std::all_of(value.begin(), value.end(),
      [](const Json& v) { return v.is_number() && std::isfinite(v.get<double>()); }))
  {
    Fail(KeyOf(index, key), "must be an array of three finite numbers, got " + DescribeJson(value),
      context);
  }
  return { value[0].get<double>(), value[1].get<double>(), value[2].get<double>() };
}

Bookmark BookmarkFromJson(const Json& object, size_t index, const std::string& context)
{
  if (!object.is_object())
  {
    Fail(KeyOf(index, ""), "must be a JSON object, got " + DescribeJson(object), context);
  }
  static const char* const known[] = { "note", "position", "direction", "up", "arc_length" };
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    if (std::find(std::begin(known), std::end(known), it.key()) == std::end(known))
    {
      Fail(KeyOf(index, Excerpt(it.key(), 40).c_str()),
        "unknown key (known: note, position, direction, up, arc_length)", context);
    }
  }
  Bookmark bookmark;
  if (object.contains("note"))
  {
    if (!object.at("note").is_string())
    {
      Fail(
        KeyOf(index, "note"), "must be a string, got " + DescribeJson(object.at("note")), context);
    }
    bookmark.Note = object.at("note").get<std::string>();
  }
  bookmark.Pose.Position = VectorAt(object, "position", index, context);
  const Eigen::Vector3d direction = VectorAt(object, "direction", index, context);
  const Eigen::Vector3d up = VectorAt(object, "up", index, context);
  if (direction.norm() < 1e-9)
  {
    Fail(KeyOf(index, "direction"), "must not be zero", context);
  }
  const Eigen::Vector3d x = direction.normalized();
  const Eigen::Vector3d y = up - up.dot(x) * x;
  if (y.norm() < 1e-6 * std::max(1.0, up.norm()))
  {
    Fail(KeyOf(index, "up"), "must not be zero or along the direction", context);
  }
  Eigen::Matrix3d m;
  m.col(0) = x;
  m.col(1) = y.normalized();
  m.col(2) = m.col(0).cross(m.col(1));
  bookmark.Pose.Orientation = Eigen::Quaterniond(m).normalized();
  if (object.contains("arc_length"))
  {
    const Json& value = object.at("arc_length");
    if (!value.is_number() || !(value.get<double>() >= 0.0) || !std::isfinite(value.get<double>()))
    {
      Fail(KeyOf(index, "arc_length"), "must be a number >= 0 (mm), got " + DescribeJson(value),
        context);
    }
    bookmark.ArcLength = value.get<double>();
  }
  return bookmark;
}

} // namespace

Json BookmarksToJson(const std::vector<Bookmark>& bookmarks)
{
  Json list = Json::array();
  for (const Bookmark& bookmark : bookmarks)
  {
    const Eigen::Vector3d& p = bookmark.Pose.Position;
    const Eigen::Vector3d d = bookmark.Pose.Direction();
    const Eigen::Vector3d u = bookmark.Pose.Up();
    Json item = { { "note", bookmark.Note }, { "position", { p.x(), p.y(), p.z() } },
      { "direction", { d.x(), d.y(), d.z() } }, { "up", { u.x(), u.y(), u.z() } } };
    if (bookmark.ArcLength >= 0)
    {
      item["arc_length"] = bookmark.ArcLength;
    }
    list.push_back(item);
  }
  return Json{ { "bookmarks", list } };
}

std::vector<Bookmark> BookmarksFromJson(const Json& json, const std::string& context)
{
  if (!json.is_object())
  {
    Fail("bookmarks", "the file must hold a JSON object", context);
  }
  for (auto it = json.begin(); it != json.end(); ++it)
  {
    if (it.key() != "bookmarks")
    {
      Fail(Excerpt(it.key(), 40), "unknown key (known: bookmarks)", context);
    }
  }
  const auto list = json.find("bookmarks");
  if (list == json.end() || !list->is_array())
  {
    Fail("bookmarks", "must be an array", context);
  }
  std::vector<Bookmark> bookmarks;
  for (size_t i = 0; i < list->size(); ++i)
  {
    bookmarks.push_back(BookmarkFromJson((*list)[i], i, context));
  }
  return bookmarks;
}

std::filesystem::path BookmarksFileFor(const std::filesystem::path& pathFile)
{
  return pathFile.parent_path() / BookmarksFileName;
}

void SaveBookmarks(const std::vector<Bookmark>& bookmarks, const std::filesystem::path& file)
{
  WriteJsonFile(file, BookmarksToJson(bookmarks));
}

std::vector<Bookmark> LoadBookmarks(const std::filesystem::path& file)
{
  return BookmarksFromJson(ReadJsonFile(file), file.string());
}

} // namespace rendering
} // namespace lumen
