#include "ingest_variants.h"

#include <gtest/gtest.h>

#include "tools/synth/variants.h"

namespace motiondb::eval {

void IngestVariants(Database& db, const Motion& source, const std::string& take, const Tags& tags,
                    uint32_t per_take, ingest::LabelTable* labels) {
  synth::VariantOptions variants;
  variants.per_take = per_take;
  for (uint32_t v = 0; v < per_take; ++v) {
    Motion variant;
    const Status made = synth::MakeVariant(source, v, variants, &variant);
    ASSERT_TRUE(made.ok()) << take << ": " << made.ToString();
    IngestOptions o;
    o.name = take + "_v" + std::to_string(v);
    IngestResult r;
    const Status s = db.Ingest(variant, o, &r);
    ASSERT_TRUE(s.ok()) << o.name << ": " << s.ToString();
    Tags row = tags;
    row.emplace_back("take", take);
    labels->rows[o.name] = std::move(row);
  }
}

}  // namespace motiondb::eval
