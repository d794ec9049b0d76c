# The body model: skeleton -> 10 leaves of the 18-node tree + landmark joints.
motiondb_stage(motiondb_body
  SOURCES
    body_api.cc
    body_map.cc
    describe.cc
    joint_names.cc
    landmark.cc
    mapping_file.cc
    name_tables.cc
    rig.cc
    topology_mapper.cc
  DEPS motiondb_core)
