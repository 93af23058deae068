// The file contract every command inherits from src/io (docs/command-line.md):
// no command may replace a file it read, and what it writes is durable.
//
// Every file the process reads through src/io (meshes, ray and point records,
// glTF buffers, and stdin when it is redirected from a file) is remembered by
// its identity: device and inode, so the same path, a path through `..`, a
// symlink and a hard link are all recognised as the same file. Every write goes
// through writeFileAtomically (mesh_io.h), which asks refuseInputOverwrite first.
#pragma once

#include <string>

namespace solidkit::io {

// Remembers the file at `path` ("-": stdin, when it is a regular file) as an
// input of this process. Paths that name no regular file (pipes, terminals,
// missing files) are ignored. Thread-safe.
void rememberInput(const std::string& path);

// Throws Error{Usage} "<path>: is the input <input>; write to another file" when
// `path` names a file rememberInput has seen (through any link or spelling).
// A path that does not exist yet never conflicts. "-" (stdout) never does.
void refuseInputOverwrite(const std::string& path);

// Forgets every remembered input (tests that read and write in one process).
void forgetInputs();

}  // namespace solidkit::io
