#pragma once
// The inbox's log: one line per event on stderr (the journal under systemd),
// "volfocus-inbox: " and a sentence. Lines name AE titles, addresses, case
// ids and the spool's keys, never a patient: a series is named by its key
// (8 bytes of the XXH64 of its Series Instance UID), which is also its
// folder in the spool, so an administrator can match the two.

#include <string>
#include <string_view>

namespace volfocus::inbox {

void logEvent(std::string_view sentence);

// 16 hex digits of XXH64 of a UID: a series' or an object's key in the spool.
std::string uidKey(std::string_view uid);

}  // namespace volfocus::inbox
