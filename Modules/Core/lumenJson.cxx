#include "lumenJson.h"

#include "lumenError.h"
#include "lumenOutput.h"

#include <fstream>
#include <sstream>

namespace lumen
{

Json ReadJsonFile(const std::filesystem::path& path)
{
  std::ifstream stream(path);
  if (!stream)
  {
    throw Error("cannot open '" + path.string() + "'");
  }
  try
  {
    return Json::parse(stream);
  }
  catch (const nlohmann::json::exception& e)
  {
    throw Error("'" + path.string() + "' is not valid JSON: " + e.what());
  }
}

void WriteJsonFile(const std::filesystem::path& path, const Json& value)
{
  WriteTextFile(path, value.dump(2) + "\n");
}

void CheckKnownKeys(
  const Json& object, std::initializer_list<const char*> known, const std::string& context)
{
  if (!object.is_object())
  {
    throw ParameterError(context + ": expected a JSON object");
  }
  for (auto it = object.begin(); it != object.end(); ++it)
  {
    bool found = false;
    for (const char* key : known)
    {
      found = found || it.key() == key;
    }
    if (!found)
    {
      std::ostringstream list;
      const char* separator = "";
      for (const char* key : known)
      {
        list << separator << key;
        separator = ", ";
      }
      throw ParameterError(
        context + ": unknown key '" + it.key() + "' (known: " + list.str() + ")");
    }
  }
}

void ThrowKeyError(const std::string& context, const char* key, const std::string& reason)
{
  throw ParameterError(context + ": key '" + key + "': " + reason);
}

} // namespace lumen
