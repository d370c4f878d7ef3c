#pragma once
// Checkpoints: the complete state of a model in one HDF5 file, so that a run restored
// from it continues bit-identically to the run that wrote it.
//
// Saved: the settings (gravity, time step mode, skin, energy tracking, reorder period, domain), the metadata,
// time, step, time step, the skin in use, rebuild count, energy (bond_break included),
// random-number generator, group names, every ball column in slot order with the named
// attributes, the detection reference (ball positions at the last rebuild and wall
// travel since), every wall, the contact-model assignment (defaults and rules, models
// and fields by name), every contact with its common data and all declared fields of its
// model, every history (name, probe spec, every, and the steps, times and values sampled
// so far), every pressure layer (membrane), and every crack record (Model::cracks, in
// order; its contact model by name).
//
// Not saved, because they are code rather than data: wall controllers, hooks, the contact
// event callback, the samplers of custom histories and the thread count. Set them again
// after restore_checkpoint, before cycling (Histories::add_custom with the saved name
// re-attaches a sampler and keeps the data; until then the history is not sampled).
// Built-in history probes get their sampler rebuilt from the saved spec.
//
// Layout (format_version 10; 1 to 9 are still read, 4 and older with a contact point per
// contact, now derived from the normal and gap, 9 and older with contact fields now
// derived, kept as results or kept another way: see checkpoint.cpp): root attributes `format` ("talus checkpoint"),
// `format_version`, `talus_version`; groups /model, /balls, /walls/<index>,
// /assignment, /contacts/<model name>, /histories/<index>, /cracks (see checkpoint.cpp).
// /histories, /cracks and the model attribute energy_bond_break were added later without
// a version change: files without them restore with no histories, no crack records and
// no bond-break energy.
#include <map>
#include <string>

namespace talus {

class Model;

inline constexpr int kCheckpointFormatVersion = 10;

// Writes the checkpoint atomically (a temporary file renamed onto `path`). Throws
// talus::Error naming the file on failure.
void save_checkpoint(const Model& model, const std::string& path);

// Restores a checkpoint into a freshly constructed model (no balls, walls, contacts,
// histories or crack records).
// Throws talus::Error naming the file and the item on a missing or unreadable file, a
// file that is not a Talus checkpoint, a missing dataset, an unknown contact model or
// field, or an invalid crack record. Everything is read and checked before the model is changed; should applying
// still fail (a saved ball or wall that no longer validates), discard the model.
void restore_checkpoint(Model& model, const std::string& path);

// The metadata of a checkpoint, read without restoring the rest (a lab test's progress is
// checked against the test before the model is replaced). Throws as restore_checkpoint.
std::map<std::string, std::string> checkpoint_metadata(const std::string& path);

}  // namespace talus
