#pragma once
/// The multi-zoom method as a run-time module: recording a region's boundary (record section) and
/// replaying a parent's recording (replay section), with the flow totals kept in the checkpoint
/// group /Modules/zoom and zoom.csv (one row per step). This is the per-run side of the method;
/// the pipeline (src/pipeline) stays above the run and chains the levels.
#include <yaml-cpp/yaml.h>

#include <memory>

#include "multizoom/config/schema.hpp"
#include "multizoom/module/module.hpp"

namespace multizoom::zoom {

/// The record and replay sections.
config::Schema schema();

/// The zoom module when record.enabled or replay.enabled in the validated tree `used` (else
/// null); validates the region and times against the frame and the initial particles `p` (the
/// mean density of a recorded region). Throws InputError naming the key.
std::unique_ptr<module::Module> make(const YAML::Node& used, const module::Frame& frame,
                                     const Particles& p);

}  // namespace multizoom::zoom
