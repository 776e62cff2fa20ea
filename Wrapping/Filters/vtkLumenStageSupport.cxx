#include "vtkLumenStageSupport.h"

#include "lumenError.h"
#include "lumenRunParameters.h"

#include <vtkAlgorithm.h>

namespace lumen
{
namespace vtkwrap
{

Json StageJson(const char* text, const char* section, const std::string& what)
{
  if (!text)
  {
    throw Error(what + ": no JSON text given");
  }
  Json json;
  try
  {
    json = Json::parse(text);
  }
  catch (const Json::parse_error& e)
  {
    throw Error(what + ": not valid JSON (" + e.what() + ")");
  }
  if (!json.is_object())
  {
    throw Error(what + ": the JSON is not an object");
  }
  return pipeline::StageSection(json, section);
}

Progress AlgorithmProgress(
  vtkAlgorithm* algorithm, std::shared_ptr<std::atomic<bool>> cancel, double begin, double end)
{
  return Progress([algorithm, begin, end](double fraction, const std::string&)
    { algorithm->UpdateProgress(begin + (end - begin) * fraction); },
    std::move(cancel));
}

void ReportError(vtkAlgorithm* algorithm, const std::string& message)
{
  vtkErrorWithObjectMacro(algorithm, << message);
}

std::string JsonText(const Json& value)
{
  return value.dump(2);
}

} // namespace vtkwrap
} // namespace lumen
