// Joint names as the body model reads them: a name is normalised (namespace
// prefix such as "mixamorig:" stripped, lower case), cut into words
// ("LeftUpLeg" -> left|up|leg, "upperleg01.L" -> upperleg|01|l), and read for
// three cues: which side of the body it names, what is left once the side and
// digits are removed (the "base", e.g. "upleg"), and whether the joint is
// part of the body at all (fingers, face, helpers and props are not).
//
// Pure functions of the name; never fail. Unknown words simply give no cue.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace motiondb::body {

enum class Side { kNone, kLeft, kRight };

// What the body model does with a joint, judged from its name alone.
enum class NameClass {
  kBody,            // an ordinary joint: a landmark candidate
  kPassThrough,     // twist/roll/helper inside a limb: never a landmark, but
                    // the limb continues below it
  kIgnoredSubtree,  // finger, face, prop, end marker, IK control, hair/cloth:
                    // the joint and everything below it are left out
};

struct JointName {
  std::string key;    // lower case, namespace prefix stripped: "leftupleg"
  std::string base;   // words without side markers, digits, noise: "upleg"
  Side side = Side::kNone;
  NameClass cls = NameClass::kBody;
  std::string_view why;  // for ignored joints: "finger", "face", "helper", ...
};

// Strips everything up to the last ':' or '|' ("mixamorig1:LeftArm" -> "LeftArm").
std::string_view StripNamespace(std::string_view name);

// Lower-cased StripNamespace(name): the key the name tables are matched on.
std::string NameKey(std::string_view name);

// Splits a name into lower-case words at non-alphanumerics, camel-case
// humps and letter/digit boundaries.
std::vector<std::string> SplitWords(std::string_view name);

JointName AnalyzeJointName(std::string_view name);

std::string_view SideName(Side s);  // "left", "right", ""

}  // namespace motiondb::body
