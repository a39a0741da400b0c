#pragma once
// The temporary files this process is writing, kept where a signal handler can
// reach them: the handler may only call async-signal-safe functions, so the
// names live in fixed buffers and are removed with unlink(2).

namespace whitted {

/// Registers `path` (copied); returns a slot for release, or -1 when every slot
/// is taken (the file is then simply not cleaned by a signal).
int register_temporary(const char* path) noexcept;
/// Forgets the slot (after the rename or the removal of its file).
void release_temporary(int slot) noexcept;
/// Unlinks every registered file. Async-signal-safe.
void unlink_registered_temporaries() noexcept;

}  // namespace whitted
