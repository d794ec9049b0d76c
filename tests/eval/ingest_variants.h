// The real-data retrieval tests' collections of variants (tools/synth/
// variants.h): every variant of a real take ingested and labelled.
#pragma once

#include <cstdint>
#include <string>

#include "motiondb/database.h"
#include "motiondb/ingest.h"

namespace motiondb::eval {

// Ingests `per_take` variants of take `take` (`source`; MakeVariant 0 ..
// per_take - 1), each named "<take>_v<i>" and labelled in *labels with `tags`
// and ("take", take). Fails the test (gtest) on any error: call it inside
// ASSERT_NO_FATAL_FAILURE.
void IngestVariants(Database& db, const Motion& source, const std::string& take, const Tags& tags,
                    uint32_t per_take, ingest::LabelTable* labels);

}  // namespace motiondb::eval
