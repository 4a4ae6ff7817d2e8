-- A database as written by schema version 1 (RigBench before tags had their own table).
-- Frozen: do not edit; tests/db/schemaMigrationTest.cpp opens it with the current program.
CREATE TABLE rigs(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL DEFAULT '');
CREATE TABLE parameter_sets(
  id INTEGER PRIMARY KEY,
  rig_id INTEGER NOT NULL REFERENCES rigs(id) ON DELETE CASCADE,
  kind TEXT NOT NULL CHECK(kind IN ('model', 'calibration')),
  name TEXT NOT NULL,
  content TEXT NOT NULL,
  provenance TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL);
CREATE INDEX parameter_sets_rig ON parameter_sets(rig_id);
CREATE TABLE runs(
  id INTEGER PRIMARY KEY,
  rig_id INTEGER REFERENCES rigs(id),
  model_parameters_id INTEGER REFERENCES parameter_sets(id),
  calibration_id INTEGER REFERENCES parameter_sets(id),
  controller TEXT NOT NULL DEFAULT '',
  config_json TEXT NOT NULL DEFAULT '{}',
  backend TEXT NOT NULL DEFAULT '',
  software_version TEXT NOT NULL DEFAULT '',
  started_at TEXT NOT NULL,
  ended_at TEXT,
  sample_rate_hz REAL NOT NULL,
  status TEXT NOT NULL
    CHECK(status IN ('recording', 'completed', 'aborted', 'tripped', 'interrupted')),
  trip_reason TEXT NOT NULL DEFAULT '',
  statistics_json TEXT NOT NULL DEFAULT '{}',
  notes TEXT NOT NULL DEFAULT '',
  tags TEXT NOT NULL DEFAULT '');
CREATE INDEX runs_started ON runs(started_at);
CREATE TABLE channels(
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  unit TEXT NOT NULL DEFAULT '',
  rate_hz REAL NOT NULL,
  UNIQUE(run_id, position),
  UNIQUE(run_id, name));
CREATE TABLE chunks(
  channel_id INTEGER NOT NULL REFERENCES channels(id) ON DELETE CASCADE,
  start_index INTEGER NOT NULL,
  count INTEGER NOT NULL,
  t_first REAL,
  t_last REAL,
  data BLOB NOT NULL,
  PRIMARY KEY(channel_id, start_index));
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  t REAL NOT NULL,
  kind TEXT NOT NULL CHECK(kind IN ('contact', 'trip', 'mode_switch', 'annotation')),
  text TEXT NOT NULL DEFAULT '',
  payload_json TEXT NOT NULL DEFAULT '');
CREATE INDEX events_run ON events(run_id, t);
INSERT INTO rigs(id, name, description) VALUES (1, 'joint prototype', 'McGill 1992 rig');
INSERT INTO runs(id, rig_id, controller, config_json, backend, software_version, started_at,
  ended_at, sample_rate_hz, status, trip_reason, statistics_json, notes, tags)
VALUES (1, 1, 'pd', '{"gains":{"kp":632,"kd":35.7}}', 'sim', '0.0.1', '2026-01-05T09:00:00.000Z',
  '2026-01-05T09:00:01.000Z', 1000, 'completed', '', '{"drops":0}', 'first light',
  'step, baseline ,pd');
INSERT INTO runs(id, rig_id, controller, config_json, backend, software_version, started_at,
  sample_rate_hz, status, notes, tags)
VALUES (2, 1, 'hinf', '{}', 'hardware', '0.0.1', '2026-01-06T09:00:00.000Z', 1000, 'tripped',
  'overpressure', '');
INSERT INTO channels(id, run_id, position, name, unit, rate_hz) VALUES (1, 1, 0, 't', 's', 1000);
INSERT INTO channels(id, run_id, position, name, unit, rate_hz) VALUES (2, 1, 1, 'lvdt1', 'm', 1000);
-- t = 0, 0.001, 0.002 and lvdt1 = 0.5, -0.25, 2 as little-endian doubles.
INSERT INTO chunks(channel_id, start_index, count, t_first, t_last, data)
VALUES (1, 0, 3, 0.0, 0.002, X'0000000000000000FCA9F1D24D62503FFCA9F1D24D62603F');
INSERT INTO chunks(channel_id, start_index, count, t_first, t_last, data)
VALUES (2, 0, 3, 0.0, 0.002, X'000000000000E03F000000000000D0BF0000000000000040');
INSERT INTO events(run_id, t, kind, text, payload_json) VALUES (1, 0.001, 'annotation', 'ok', '');
PRAGMA application_id = 1380074562;
PRAGMA user_version = 1;
