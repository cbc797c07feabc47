#pragma once
// The history database schema and its versioned migrations (PRAGMA user_version). Migration N
// takes a database from version N - 1 to N; they are append-only: a released migration is never
// edited, a change is a new migration. docs/STORE.md describes every table.

#include "daemon/store/connection.hpp"

namespace gravitas::daemon::store {

/// The schema version this binary writes and reads.
inline constexpr int kSchemaVersion = 10;
/// PRAGMA application_id of a gravitas history database ("GRVT"), so that a foreign SQLite file
/// is recognised and refused rather than modified.
inline constexpr int kApplicationId = 0x47525654;

/// Brings `connection` from its current user_version to `target_version` (1..kSchemaVersion),
/// one transaction per migration. Precondition: the caller has checked that the database is
/// ours (or empty) and not newer than `target_version`. Tests use a target below kSchemaVersion
/// to build databases of a previous version.
void migrate(const Connection& connection, int target_version);

}  // namespace gravitas::daemon::store
