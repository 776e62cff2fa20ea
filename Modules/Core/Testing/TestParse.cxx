#include "lumenError.h"
#include "lumenJson.h"
#include "lumenOutput.h"
#include "lumenParse.h"
#include "lumenTestSupport.h"

TEST(Parse, TriplesAndPoints)
{
  const auto t = lumen::ParseTriple("0.9,0.9, 2", "--spacing");
  EXPECT_DOUBLE_EQ(t[0], 0.9);
  EXPECT_DOUBLE_EQ(t[2], 2.0);
  double radius = 0;
  const auto p = lumen::ParsePoint("-10.5,3e1,7,4", "--seed", &radius);
  EXPECT_DOUBLE_EQ(p[0], -10.5);
  EXPECT_DOUBLE_EQ(p[1], 30.0);
  EXPECT_DOUBLE_EQ(radius, 4.0);
}

TEST(Parse, MalformedValuesNameTheParameter)
{
  for (const char* bad : { "", "1,2", "1,2,3,4", "1,,3", "a,b,c", "1,2,nan", "1,2,3x", "1e999,0,0" })
  {
    try
    {
      lumen::ParseTriple(bad, "--spacing");
      ADD_FAILURE() << "accepted '" << bad << "'";
    }
    catch (const lumen::ParameterError& e)
    {
      EXPECT_EQ(std::string(e.what()).rfind("--spacing: ", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(lumen::ParsePoint("1,2,3,4", "--end"), lumen::ParameterError);
}

TEST(Json, UnknownKeyAndWrongTypeAreNamed)
{
  const lumen::Json j = { { "size", "small" }, { "seed", 3 }, { "colour", 1 } };
  try
  {
    lumen::CheckKnownKeys(j, { "size", "seed" }, "params.json");
    ADD_FAILURE() << "unknown key accepted";
  }
  catch (const lumen::ParameterError& e)
  {
    EXPECT_NE(std::string(e.what()).find("'colour'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("params.json"), std::string::npos) << e.what();
  }
  int seed = 0;
  lumen::ReadIfPresent(j, "seed", seed, "params.json");
  EXPECT_EQ(seed, 3);
  double notThere = 7.0;
  lumen::ReadIfPresent(j, "noise", notThere, "params.json");
  EXPECT_EQ(notThere, 7.0);
  int wrong = 0;
  EXPECT_THROW(lumen::ReadIfPresent(j, "size", wrong, "params.json"), lumen::ParameterError);
}

TEST(Json, ReadErrorsNameTheFile)
{
  lumen::test::ScratchFolder scratch;
  lumen::WriteJsonFile(scratch / "ok.json", lumen::Json{ { "a", 1 } });
  EXPECT_EQ(lumen::ReadJsonFile(scratch / "ok.json")["a"], 1);
  lumen::WriteTextFile(scratch / "bad.json", "{ \"a\": ");
  try
  {
    lumen::ReadJsonFile(scratch / "bad.json");
    ADD_FAILURE();
  }
  catch (const lumen::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos);
  }
  EXPECT_THROW(lumen::ReadJsonFile(scratch / "missing.json"), lumen::Error);
}
