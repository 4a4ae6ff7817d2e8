-- A database as written by schema version 3 (before the 'refused' run status and 'refusal' events).
-- Frozen: do not edit; tests/db/schemaMigrationTest.cpp opens it with the current program.
-- Made from schemaV1.sql with the v2 and v3 migrations applied by hand, plus one parameter_change event.
PRAGMA foreign_keys=OFF;
CREATE TABLE rigs(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL DEFAULT '');
INSERT INTO rigs VALUES(1,'joint prototype','McGill 1992 rig');
CREATE TABLE parameter_sets(
  id INTEGER PRIMARY KEY,
  rig_id INTEGER NOT NULL REFERENCES rigs(id) ON DELETE CASCADE,
  kind TEXT NOT NULL CHECK(kind IN ('model', 'calibration')),
  name TEXT NOT NULL,
  content TEXT NOT NULL,
  provenance TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL);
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
  notes TEXT NOT NULL DEFAULT '');
INSERT INTO runs VALUES(1,1,NULL,NULL,'pd','{"gains":{"kp":632,"kd":35.7}}','sim','0.0.1','2026-01-05T09:00:00.000Z','2026-01-05T09:00:01.000Z',1000.0,'completed','','{"drops":0}','first light');
INSERT INTO runs VALUES(2,1,NULL,NULL,'hinf','{}','hardware','0.0.1','2026-01-06T09:00:00.000Z',NULL,1000.0,'tripped','','{}','overpressure');
CREATE TABLE channels(
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  unit TEXT NOT NULL DEFAULT '',
  rate_hz REAL NOT NULL,
  UNIQUE(run_id, position),
  UNIQUE(run_id, name));
INSERT INTO channels VALUES(1,1,0,'t','s',1000.0);
INSERT INTO channels VALUES(2,1,1,'lvdt1','m',1000.0);
CREATE TABLE chunks(
  channel_id INTEGER NOT NULL REFERENCES channels(id) ON DELETE CASCADE,
  start_index INTEGER NOT NULL,
  count INTEGER NOT NULL,
  t_first REAL,
  t_last REAL,
  data BLOB NOT NULL,
  PRIMARY KEY(channel_id, start_index));
INSERT INTO chunks VALUES(1,0,3,0.0,0.0020000000000000000416,X'0000000000000000fca9f1d24d62503ffca9f1d24d62603f');
INSERT INTO chunks VALUES(2,0,3,0.0,0.0020000000000000000416,X'000000000000e03f000000000000d0bf0000000000000040');
CREATE TABLE run_tags(run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, tag TEXT NOT NULL, PRIMARY KEY(run_id, tag)) WITHOUT ROWID;
INSERT INTO run_tags VALUES(1,'baseline');
INSERT INTO run_tags VALUES(1,'pd');
INSERT INTO run_tags VALUES(1,'step');
CREATE TABLE IF NOT EXISTS "events"(id INTEGER PRIMARY KEY, run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, t REAL NOT NULL, kind TEXT NOT NULL CHECK(kind IN ('contact', 'trip', 'mode_switch', 'annotation', 'parameter_change')), text TEXT NOT NULL DEFAULT '', payload_json TEXT NOT NULL DEFAULT '');
INSERT INTO events VALUES(1,1,0.0010000000000000000208,'annotation','ok','');
INSERT INTO events VALUES(2,1,0.0010000000000000000208,'parameter_change','pd.kp 632 -> 700','{"tick": 1}');
CREATE INDEX parameter_sets_rig ON parameter_sets(rig_id);
CREATE INDEX runs_started ON runs(started_at);
CREATE INDEX runs_rig ON runs(rig_id);
CREATE INDEX runs_controller ON runs(controller);
CREATE INDEX events_run ON events(run_id, t);
PRAGMA application_id = 1380074562;
PRAGMA user_version = 3;
