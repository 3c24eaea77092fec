// Overrides of a config document by field path, before it is read: `--set PATH=VALUE` on the
// command line and `set={"PATH": value}` in the Python package. The document is then read by
// the command's own reader, so an overridden value is validated exactly like one in the file.
#pragma once

#include <string>
#include <vector>

#include "core/io/file_io.h"

namespace reinit {

// set the field at `path` ("pushes[0].force", "base.dt", "stop.duration", "axes[1].values[2]")
// of doc to value. In a document with a "base" scenario (sweep, critical), a path whose first
// key is a scenario field and not a key of the document itself goes into base, so
// "pushes[0].force" and "base.pushes[0].force" name the same field. Missing object keys are
// created (the reader then refuses unknown ones); a list index may name an element or the one
// past the end (appended). ConfigError at `where` (e.g. "--set pushes[0].force") naming the
// path when the path is malformed or runs through a value that is not an object or list.
void apply_override(Json& doc, const std::string& path, const Json& value, const std::string& where);

// "PATH=VALUE" as --set gives it: VALUE is read as JSON when it is JSON (120, true, [1, 2],
// "x", {"a": 1}) and as a string otherwise (linear, square); ConfigError naming --set when
// there is no '=' or no path
void apply_set_argument(Json& doc, const std::string& arg);
void apply_set_arguments(Json& doc, const std::vector<std::string>& args);

}  // namespace reinit
