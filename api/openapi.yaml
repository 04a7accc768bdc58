openapi: 3.0.3
info:
  title: slosh simulation service
  version: 0.1.0
  description: |
    `sloshd` runs seismic sloshing simulations of rectangular liquid storage tanks: a 2-D weakly
    compressible SPH engine (Güray, Yazıcı & Aksel 2018) or a linear modal model, driven by an
    earthquake record. Upload a record once (`POST /v1/records`), submit jobs that use it
    (`POST /v1/jobs`), poll them (`GET /v1/jobs/{id}`) and download the results as JSON, CSV or
    HDF5.

    Jobs wait in a bounded FIFO queue and run on a fixed number of worker threads. Everything
    accepted is kept in the server's data directory, written atomically; after a restart the
    finished jobs and the records are all there, and jobs that were queued or running run again
    to completion.

    Every error answer has the body `{"error": {"code", "message", "field"}}`; `field` is the
    path of the offending value (`tank.fill_height`, `output.probes[1].x`) or null. Every answer
    carries `X-Content-Type-Options: nosniff`.

    Authentication: when the server is started with a token (`SLOSH_TOKEN` or `--token-file`),
    every endpoint except `GET /healthz` and the web page (`GET /` and its files under `/web/`)
    requires `Authorization: Bearer <token>` (the `bearerAuth` scheme); a request without it,
    with another scheme or with a wrong token is answered 401 `unauthorized` with
    `WWW-Authenticate: Bearer`, whatever its path. Without a token the server is open; it
    listens on 127.0.0.1 unless told otherwise.

    Limits (request body size, record samples, particles, simulated duration, time steps) are set
    when the server starts; a request over one is answered 413 (the body) or 422 (the others)
    with a message that names the limit.

    Connections (`x-connection-limits` below gives each flag and default): a request's line and
    headers must arrive within `header_timeout` of its connection opening (or of the previous
    answer on a kept-alive connection), and its body within `body_timeout` of the headers, with
    no more than 5 s between two bytes; otherwise it is answered 408 `request_timeout` (when
    part of it arrived) and the connection is closed. Headers over 64 KiB are answered 431. At
    most `max_connections` connections are open at once, and `max_connections_per_client` from
    one client address; a connection over either is answered at once, 503 or 429
    `too_many_connections` with `Retry-After: 1`, and closed. Every open connection is served
    by a thread of its own, so slow clients do not delay the others. Behind a reverse proxy all
    clients have the proxy's address: the server is then started with
    `max_connections_per_client` equal to `max_connections`.

    A method that a path does not have is answered 405 `method_not_allowed` with an `Allow`
    header listing those it has (every path listed here), before its body is read; a path
    that is not listed is 404. A record or job that the server cannot store (a full disk) is
    answered 507 `insufficient_storage`, the message naming the cause (`no space left on
    device`); nothing of it is kept. A job whose results cannot be written ends `failed`, its
    `error` naming the cause and the file, and keeps no result file. No message holds a path
    of the server.
  x-connection-limits:
    header_timeout: {flag: --header-timeout, default: 10, unit: s}
    body_timeout: {flag: --body-timeout, default: 60, unit: s}
    max_connections: {flag: --max-connections, default: 512}
    max_connections_per_client: {flag: --max-connections-per-client, default: 32}
  license:
    name: see the repository
servers:
  - url: http://127.0.0.1:8080
security:
  - bearerAuth: []
tags:
  - name: records
  - name: jobs
  - name: results
  - name: service
  - name: web

paths:
  /healthz:
    get:
      tags: [service]
      summary: Liveness and queue depth
      description: Open even when the server requires a bearer token.
      operationId: health
      security: []
      responses:
        "200":
          description: The server is up.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}

  /:
    get:
      tags: [web]
      summary: The web page
      description: |
        A single page (HTML; its script and style sheet are under `/web/`) to upload or pick a
        record, describe the tank, run a job, watch its progress and look at the result: the
        gauges' elevation chart, the peaks, the freeboard check and an animation of the
        particles (from `/v1/jobs/{id}/frames`), with the download links. It is embedded in the
        server, loads nothing from elsewhere (`Content-Security-Policy: default-src 'self'`)
        and is served without a token; the API calls it makes carry the token the user pastes.
      operationId: webPage
      security: []
      responses:
        "200":
          description: The page.
          content:
            text/html:
              schema: {type: string}

  /web/{name}:
    parameters:
      - name: name
        in: path
        required: true
        description: A file of the page (`app.js`, `app.css`).
        schema: {type: string}
    get:
      tags: [web]
      summary: A file of the web page
      operationId: webFile
      security: []
      responses:
        "200":
          description: The file (text/javascript or text/css).
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
        "404": {$ref: "#/components/responses/NotFound"}
        "401":
          description: >-
            A name that is not one of the page's files, asked without a token on a server
            that requires one (`unauthorized`), like any other path.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}

  /v1/version:
    get:
      tags: [service]
      summary: Server and API version
      operationId: version
      responses:
        "200":
          description: The versions.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Version"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/openapi.yaml:
    get:
      tags: [service]
      summary: This document
      operationId: openapi
      responses:
        "200":
          description: The OpenAPI document the server was built with.
          content:
            application/yaml:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/records:
    post:
      tags: [records]
      summary: Upload an earthquake record
      description: |
        The body is the record file itself (any content type other than multipart, e.g.
        `text/plain`), or `multipart/form-data` with a `file` part (its file name becomes the
        record's name). The record is parsed at once; the original text is stored and parsed
        again whenever a job uses the record.
      operationId: createRecord
      parameters:
        - name: format
          in: query
          description: The file format; detected when absent (AT2 when a header line gives NPTS and DT).
          schema: {type: string, enum: [at2, csv]}
        - name: name
          in: query
          description: A name for the record (at most 200 characters); wins over the file name.
          schema: {type: string, maxLength: 200}
        - name: dt
          in: query
          description: CSV only, s between samples of a one-column file.
          schema: {type: number, exclusiveMinimum: true, minimum: 0}
        - name: units
          in: query
          description: CSV only, the units of the accelerations (AT2 records are in g).
          schema: {type: string, enum: [g, m/s2], default: g}
      requestBody:
        required: true
        content:
          text/plain:
            schema: {type: string}
            example: |
              time,accel
              0.00,0.000
              0.01,0.012
          multipart/form-data:
            schema:
              type: object
              required: [file]
              properties:
                file: {type: string, format: binary}
      responses:
        "201":
          description: Stored.
          headers:
            Location:
              description: /v1/records/{id}
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Record"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "422": {$ref: "#/components/responses/Unprocessable"}
        "507": {$ref: "#/components/responses/InsufficientStorage"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    get:
      tags: [records]
      summary: List the stored records, oldest first
      operationId: listRecords
      responses:
        "200":
          description: The records.
          content:
            application/json:
              schema:
                type: object
                required: [records, count]
                properties:
                  records:
                    type: array
                    items: {$ref: "#/components/schemas/Record"}
                  count: {type: integer}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/records/{id}:
    parameters:
      - $ref: "#/components/parameters/RecordId"
    get:
      tags: [records]
      summary: One record's summary
      operationId: getRecord
      responses:
        "200":
          description: The record.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Record"}
        "404": {$ref: "#/components/responses/NotFound"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    delete:
      tags: [records]
      summary: Delete a record
      description: Finished jobs that used the record keep their results.
      operationId: deleteRecord
      responses:
        "204":
          description: Deleted.
        "404": {$ref: "#/components/responses/NotFound"}
        "409":
          description: Queued or running jobs use the record (code `conflict`); the message lists them.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/records/{id}/samples:
    parameters:
      - $ref: "#/components/parameters/RecordId"
    get:
      tags: [records]
      summary: A record's samples for plotting, thinned
      description: |
        The record as stored (before any job's scaling or window), in g. With more than
        `max_points` samples the record is cut into `max_points / 2` runs of consecutive samples
        and the smallest and the largest of each run are kept, in time order, so that a plot
        keeps every peak (the PGA among them). Accelerations are rounded to 4 significant digits
        of the PGA, times to 4 of the sample spacing.
      operationId: getRecordSamples
      parameters:
        - name: max_points
          in: query
          description: The most samples to return.
          schema: {type: integer, minimum: 2, maximum: 200000, default: 2000}
      responses:
        "200":
          description: The samples.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/RecordSamples"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs:
    post:
      tags: [jobs]
      summary: Submit a job
      description: |
        The body is a job document (JSON; see `JobDocument`), where `excitation.record` may be
        `{"id": "<record id>"}` for a stored record. File paths (`{"path": ...}`) are not
        accepted: upload the record instead.

        Or `multipart/form-data` with a `job` part (the JSON document) and a `record` part (the
        record file), so that `curl -F job=@job.json -F record=@I-ELC180.AT2` submits everything
        at once. The record part is stored as a record of its own and the stored job refers to it
        by id; its format is detected, or taken from `excitation.record.format`, and
        `excitation.record` may then give only `format`, `dt`, `units` and `name`.

        The document is validated before it is queued: 400 for malformed JSON or multipart, 422
        for a valid document with an invalid value (the error names the field) or over a limit
        (the message names the limit), 429 with `Retry-After` when the queue is full.
      operationId: createJob
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/JobDocument"}
          multipart/form-data:
            schema:
              type: object
              required: [job]
              properties:
                job:
                  type: string
                  format: binary
                  description: The job document (JSON).
                record:
                  type: string
                  format: binary
                  description: The record file (PEER AT2 or CSV).
      responses:
        "202":
          description: Accepted and queued.
          headers:
            Location:
              description: /v1/jobs/{id}
              schema: {type: string}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/JobAccepted"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415":
          description: >-
            The body is neither JSON nor multipart (`unsupported_media_type`, field
            Content-Type); text/plain and application/x-www-form-urlencoded are read as JSON.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "422": {$ref: "#/components/responses/Unprocessable"}
        "429":
          description: The queue is full (code `queue_full`).
          headers:
            Retry-After:
              description: Seconds to wait before trying again.
              schema: {type: integer}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "503":
          description: The server is shutting down (code `unavailable`).
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Error"}
        "507": {$ref: "#/components/responses/InsufficientStorage"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    get:
      tags: [jobs]
      summary: List the jobs, oldest first
      description: The list leaves out each job's effective parameters; GET /v1/jobs/{id} has them.
      operationId: listJobs
      parameters:
        - name: status
          in: query
          description: Only the jobs with this status.
          schema: {$ref: "#/components/schemas/JobStatus"}
      responses:
        "200":
          description: The jobs.
          content:
            application/json:
              schema:
                type: object
                required: [jobs, count]
                properties:
                  jobs:
                    type: array
                    items: {$ref: "#/components/schemas/Job"}
                  count: {type: integer}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [jobs]
      summary: A job's status, progress and effective parameters
      description: Poll this while the job runs; progress is updated about twice a second.
      operationId: getJob
      responses:
        "200":
          description: The job.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "404": {$ref: "#/components/responses/NotFound"}
        "401": {$ref: "#/components/responses/Unauthorized"}
    delete:
      tags: [jobs]
      summary: Cancel a queued or running job, or delete a finished one
      description: |
        A queued job is cancelled at once. A running job is asked to stop (the engine checks
        every 256 time steps, so it stops within a fraction of a second); the answer comes when
        it has (200), or after 10 s with the job still running (202). A finished job
        (succeeded, failed, diverged or cancelled) is deleted with all its files (204).
      operationId: deleteJob
      responses:
        "200":
          description: Cancelled; the job with status `cancelled`.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "202":
          description: Asked to stop, still running.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Job"}
        "204":
          description: Deleted.
        "404": {$ref: "#/components/responses/NotFound"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/result:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [results]
      summary: The result document (JSON), without the particle snapshots
      description: |
        Time series, probe elevations, force, peaks and diagnostics. Available once the job has
        succeeded, and also when it diverged (the arrays then hold what was computed up to the
        failure; `status` and `reason` say so). The snapshots are left out (`snapshots` is
        empty, `snapshot_count` says how many there are): fetch them under `/snapshots`.
        `every` and `t0`/`t1` thin the series alike; peaks are always those of the whole run.
      operationId: getResult
      parameters:
        - name: every
          in: query
          description: Keep the first and every N-th time sample after it.
          schema: {type: integer, minimum: 1, default: 1}
        - name: t0
          in: query
          description: s, keep samples at t >= t0.
          schema: {type: number}
        - name: t1
          in: query
          description: s, keep samples at t <= t1.
          schema: {type: number}
      responses:
        "200":
          description: The result.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Result"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/result.csv:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [results]
      summary: The time series as CSV
      description: "Header `t,<probe names...>,force,kinetic_energy,moment_ebp,moment_ibp,roof_force,pressure_<gauge names...>`, one row per output time."
      operationId: getResultCsv
      responses:
        "200":
          description: The CSV file.
          content:
            text/csv:
              schema: {type: string}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/result.h5:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [results]
      summary: The engine's HDF5 file
      description: |
        `/parameters` (attributes), `/record/{time,accel}`, `/time`, `/probes/<name>`, `/force`,
        `/pressure_probes/<name>` (attributes `wall`, `at`), `/moment/{ebp,ibp}`, `/roof_force`,
        `/peaks`, `/diagnostics`, `/snapshots/<i>/{position,velocity,density,pressure,surface}`.
        Sent as an attachment named `<id>.h5`.
      operationId: getResultH5
      responses:
        "200":
          description: The HDF5 file.
          headers:
            Content-Disposition:
              description: attachment; filename="<id>.h5"
              schema: {type: string}
          content:
            application/x-hdf5:
              schema: {type: string, format: binary}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/snapshots:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [results]
      summary: The particle snapshots of a job
      operationId: listSnapshots
      responses:
        "200":
          description: One entry per snapshot (none for the linear model).
          content:
            application/json:
              schema: {$ref: "#/components/schemas/SnapshotList"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/snapshots/{index}:
    parameters:
      - $ref: "#/components/parameters/JobId"
      - name: index
        in: path
        required: true
        description: From 0, as listed by /snapshots.
        schema: {type: integer, minimum: 0}
    get:
      tags: [results]
      summary: One particle snapshot
      operationId: getSnapshot
      responses:
        "200":
          description: Particles and free surface at one instant.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Snapshot"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

  /v1/jobs/{id}/frames:
    parameters:
      - $ref: "#/components/parameters/JobId"
    get:
      tags: [results]
      summary: The snapshots as light animation frames
      description: |
        At most `max_frames` of the job's snapshots, evenly spread over them (the first and the
        last always among them; snapshot `round(k (n - 1) / (max_frames - 1))` for k = 0, 1,
        ...), each as flat arrays: `position` and `surface` as `[x0, y0, x1, y1, ...]` (m),
        `pressure` (Pa) and `speed` (m/s, the magnitude of the velocity relative to the tank)
        per particle, in the particle order of `/snapshots/{index}`. Values are rounded to a
        power of ten (`quantum`): positions to 4 significant digits of the tank's larger side,
        pressure and speed to 3 of the largest value among the frames served. `range` gives the
        smallest and largest pressure and speed served, for a colour scale. Ask for the frames
        when the job is submitted with `"output": {"snapshots": {"every": s}}`. A job without
        snapshots (the linear model) has no frames (`count` 0).
      operationId: getFrames
      parameters:
        - name: max_frames
          in: query
          description: The most frames to return.
          schema: {type: integer, minimum: 1, maximum: 2000, default: 100}
      responses:
        "200":
          description: The frames.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Frames"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/NotReady"}
        "401": {$ref: "#/components/responses/Unauthorized"}

components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: |
        Required only when sloshd was started with SLOSH_TOKEN or --token-file; the token is
        that value (compared in constant time). GET /healthz never needs it.

  parameters:
    JobId:
      name: id
      in: path
      required: true
      description: 32 lowercase hexadecimal digits; anything else is answered 404.
      schema: {type: string, pattern: "^[0-9a-f]{32}$"}
    RecordId:
      name: id
      in: path
      required: true
      description: 32 lowercase hexadecimal digits; anything else is answered 404.
      schema: {type: string, pattern: "^[0-9a-f]{32}$"}

  responses:
    Unauthorized:
      description: |
        The server requires a bearer token and the request has none, uses another scheme or has
        a wrong one (`unauthorized`). The answer carries `WWW-Authenticate: Bearer`.
      headers:
        WWW-Authenticate:
          schema: {type: string}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    BadRequest:
      description: |
        Malformed JSON (`invalid_json`), a malformed or truncated multipart body or a missing part
        (`invalid_multipart`), a bad query parameter (`invalid_parameter`, `field` names it), or
        a malformed request (`invalid_request`).
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    TooLarge:
      description: The body exceeds max_body_bytes (`too_large`; the message names the limit).
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Unprocessable:
      description: |
        Valid JSON with an invalid value (`invalid_field`, `field` is its path; values over a limit
        name the limit, e.g. max_particles), or a record that cannot be parsed (`invalid_record`;
        the message names the line).
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    NotFound:
      description: No such record, job or snapshot, or no such route (`not_found`).
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    NotReady:
      description: |
        The job has no results (yet): it is queued or running, failed, or was cancelled
        (`not_ready`; the message says which).
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    MethodNotAllowed:
      description: |
        The path has no such method (`method_not_allowed`); `Allow` lists those it has. Any
        path of this document may answer it.
      headers:
        Allow:
          schema: {type: string, example: "GET, HEAD, DELETE"}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    InsufficientStorage:
      description: |
        The server cannot store it (`insufficient_storage`; the message names the cause, such
        as `no space left on device`); nothing of the request was kept.
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    RequestTimeout:
      description: |
        The request's headers did not arrive within header_timeout, or its body within
        body_timeout (`request_timeout`); the connection is closed. Any path may answer it.
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    TooManyConnections:
      description: |
        The client address (429) or the server (503) has as many connections open as it may
        (`too_many_connections`, `Retry-After: 1`); the connection is closed. Any path may
        answer it.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}

  schemas:
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message, field]
          properties:
            code:
              type: string
              enum: [invalid_json, invalid_multipart, invalid_parameter, invalid_request,
                     invalid_field, invalid_record, not_found, not_ready, conflict, queue_full,
                     too_large, unavailable, internal_error, unauthorized, method_not_allowed,
                     request_timeout, too_many_connections, insufficient_storage]
            message: {type: string}
            field:
              type: string
              nullable: true
              description: The path of the offending value, or null.
      example:
        error:
          code: invalid_field
          message: "tank.fill_height: must be below tank.height (0.4 m), got 0.45"
          field: tank.fill_height

    Health:
      type: object
      required: [status, queue_depth, running, workers]
      properties:
        status: {type: string, enum: [ok]}
        queue_depth: {type: integer, description: "Jobs waiting for a worker."}
        running: {type: integer, description: "Jobs running now."}
        workers: {type: integer}

    Version:
      type: object
      required: [version, api]
      properties:
        version: {type: string, example: 0.1.0}
        api: {type: string, example: v1}

    Record:
      type: object
      required: [id, name, format, npts, dt, duration, pga_g, pga_time, created]
      properties:
        id: {type: string, pattern: "^[0-9a-f]{32}$"}
        name: {type: string}
        format: {type: string, enum: [at2, csv]}
        npts: {type: integer, description: "Number of samples."}
        dt: {type: number, description: "s, the sample spacing (the mean spacing if non-uniform)."}
        duration: {type: number, description: "s, last sample time minus the first."}
        pga_g: {type: number, description: "g, peak absolute ground acceleration."}
        pga_time: {type: number, description: "s, time of the peak."}
        created: {type: string, format: date-time}
        units: {type: string, enum: [g, m/s2], description: "The units the file was read in."}
        csv_dt:
          type: number
          nullable: true
          description: s, the dt a one-column CSV was read with.
        links:
          type: object
          properties:
            self: {type: string}

    JobStatus:
      type: string
      description: >-
        out_of_range: the model stopped where its premises stop (the potential-flow model's
        limits: surface slope, overturning, roof, bottom), with the reason and the time; its
        results hold what was computed until then, as for diverged.
      enum: [queued, running, succeeded, failed, diverged, cancelled, out_of_range]

    JobLinks:
      type: object
      properties:
        self: {type: string}
        result: {type: string}
        result_csv: {type: string}
        result_h5: {type: string}
        snapshots: {type: string}

    JobAccepted:
      type: object
      required: [id, status, links]
      properties:
        id: {type: string, pattern: "^[0-9a-f]{32}$"}
        status: {type: string, enum: [queued]}
        created: {type: string, format: date-time}
        links: {$ref: "#/components/schemas/JobLinks"}

    Job:
      type: object
      required: [id, status, progress, created, links]
      properties:
        id: {type: string, pattern: "^[0-9a-f]{32}$"}
        status: {$ref: "#/components/schemas/JobStatus"}
        progress: {type: number, minimum: 0, maximum: 1, description: "Fraction of the simulated span."}
        sim_time: {type: number, description: "s, simulated time reached (record time base)."}
        steps_per_second: {type: number}
        eta_seconds: {type: number, description: "s of wall time left, estimated from the rate so far; 0 while queued and until the first estimate (256 steps into the run)."}
        created: {type: string, format: date-time}
        started: {type: string, format: date-time, nullable: true}
        finished: {type: string, format: date-time, nullable: true}
        error:
          type: string
          nullable: true
          description: When failed, what went wrong.
        reason:
          type: string
          nullable: true
          description: When diverged, what failed, where and when; when out_of_range, which limit was reached, where and when; when cancelled, when.
        record_id:
          type: string
          nullable: true
          description: The stored record the job uses.
        effective:
          type: object
          additionalProperties: true
          description: |
            Every input after defaults and everything derived (particles, dx, dy, h, mass, c0, B,
            dt, steps, the scaled record's PGA). Left out of the job list.
        links: {$ref: "#/components/schemas/JobLinks"}

    JobDocument:
      type: object
      description: |
        The job document of the engine (docs/job.md). Unknown keys are rejected.
        Lengths in m, times in s, x from the left wall.
      required: [tank, excitation]
      additionalProperties: false
      properties:
        model:
          type: string
          enum: [sph, linear, potential, auto]
          default: sph
          description: '"auto" runs the linear model when its peak stays within 0.1 of the depth, a slope k1 eta of 0.1, half the freeboard, and h/L >= 0.1; SPH otherwise.'
        tank:
          type: object
          required: [length, height, fill_height]
          additionalProperties: false
          properties:
            length: {type: number}
            breadth: {type: number, default: 1.0}
            height: {type: number}
            fill_height: {type: number}
        fluid:
          type: object
          additionalProperties: false
          properties:
            density: {type: number, default: 1000}
            viscosity: {type: number, default: 0.001}
        excitation:
          type: object
          required: [record]
          additionalProperties: false
          properties:
            record:
              description: |
                One of: `{"id"}` (a stored record), `{"format", "data"}` (the file text inline),
                `{"dt", "accel", "units"}` (samples inline), `{"synthetic": {"duration", "dt",
                "pga_g", "seed"}}`. With a multipart `record` part: only `format`, `dt`,
                `units`, `name`.
              type: object
              properties:
                id: {type: string}
                format: {type: string, enum: [at2, csv]}
                data: {type: string}
                dt: {type: number}
                accel:
                  type: array
                  items: {type: number}
                units: {type: string, enum: [g, m/s2]}
                name: {type: string}
                synthetic:
                  type: object
                  properties:
                    duration: {type: number}
                    dt: {type: number}
                    pga_g: {type: number}
                    seed: {type: integer}
            scale_to_pga: {type: number, description: "Scale the record to this peak (g)."}
            scale: {type: number, description: "Scale the record by this factor."}
            start: {type: number}
            end: {type: number}
            vertical:
              type: object
              additionalProperties: false
              required: [record]
              description: >-
                Vertical shaking, positive up, on the same window as the horizontal record: a
                record in any form `record` takes (a stored one by `{"id"}` included; not as a
                multipart part), scaled on its own. SPH feels -(g + a_v) along y; the linear
                model adds the rigid rho a_v (h - y) to its pressures and ignores parametric
                sloshing (its pressure_filter says so); model auto runs SPH when the vertical
                peak exceeds 0.3 g.
              properties:
                record: {type: object, description: "As excitation.record."}
                scale_to_pga: {type: number, description: "Scale the vertical record to this peak (g)."}
                scale: {type: number, description: "Scale the vertical record by this factor."}
        numerics:
          # numerics schema: generated from the table in api/src/numerics_table.cpp by "cmake --build build --target openapi_numerics"; do not edit
          {
            "type": "object",
            "description": "Numerical choices of the SPH model: a preset, then any field below overriding it (generated from api/src/numerics_table.cpp). Unknown keys are rejected.",
            "additionalProperties": false,
            "properties": {
              "preset": {"type": "string", "enum": ["paper", "accurate", "fast"], "default": "paper", "description": "The defaults that every other field overrides: \"paper\" the seed paper's method and numbers, \"accurate\" the most accurate configuration measured, \"fast\" the cheapest whose measured error stays within 5 % (docs/accuracy.md)."},
              "resolution": {"type": "string", "enum": ["auto"], "description": "\"auto\": particles_x becomes the coarsest measured spacing whose expected error on the peak elevation meets tolerance, for the job's kernel and beta; not with particles_x."},
              "tolerance": {"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 1.0, "default": 0.05, "description": "Relative error on the peak elevation that \"resolution\": \"auto\" must meet; only with it."},
              "kernel": {"type": "string", "enum": ["spiky", "wendland_c2"], "default": "spiky", "x-preset-defaults": {"paper": "spiky", "accurate": "wendland_c2", "fast": "wendland_c2"}, "description": "Smoothing kernel: \"spiky\" (seed eq. 4) or \"wendland_c2\" (Wendland 1995, not in the paper). Default by preset: paper spiky, accurate wendland_c2, fast wendland_c2."},
              "integrator": {"type": "string", "enum": ["ab4", "symplectic"], "default": "ab4", "x-preset-defaults": {"paper": "ab4", "accurate": "symplectic", "fast": "symplectic"}, "description": "Time integrator: \"ab4\" (Adams-Bashforth 4, Crank-Nicolson positions, seed eqs. 16-18) or \"symplectic\" (kick-drift-kick Stormer-Verlet, not in the paper). Default by preset: paper ab4, accurate symplectic, fast symplectic."},
              "particles_x": {"type": "integer", "minimum": 4, "maximum": 100000, "default": 60, "x-preset-defaults": {"paper": 60, "accurate": 80, "fast": 30}, "description": "Particles across the tank length: dx = length / particles_x. Default by preset: paper 60, accurate 80, fast 30."},
              "particles_y": {"type": "integer", "minimum": 0, "maximum": 100000, "default": 0, "description": "Particles across the fill depth; 0 takes round(fill_height / dx) (15 in the paper's tank), and the effective parameters echo the count used."},
              "beta": {"type": "number", "minimum": 1.0, "maximum": 6.0, "default": 2.0, "x-preset-defaults": {"paper": 2.0, "accurate": 4.0, "fast": 3.0}, "description": "Smoothing length over the particle spacing: h = beta max(dx, dy) (seed section 2.1). Default by preset: paper 2.0, accurate 4.0, fast 3.0."},
              "dt": {"oneOf": [{"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 0.01}, {"type": "string", "enum": ["auto"]}], "default": 5.0e-05, "x-preset-defaults": {"paper": 5.0e-05, "accurate": "auto", "fast": "auto"}, "description": "Fixed time step (seed section 3.3), or \"auto\": the step of the stability criteria times dt_safety (docs/stability.md). Unit: s. Default by preset: paper 5e-05, accurate auto, fast auto."},
              "dt_safety": {"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 1.0, "default": 1.0, "description": "Factor on the automatic time step (dt \"auto\"); below 1 is more cautious."},
              "gamma": {"type": "number", "minimum": 1.0, "maximum": 10.0, "default": 7.0, "description": "Tait exponent (seed eq. 13)."},
              "b_coefficient": {"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 1000000.0, "default": 200.0, "description": "Tait stiffness factor: B = b_coefficient rho0 g fill_height / gamma (seed eq. 13)."},
              "restitution": {"type": "number", "minimum": 0.0, "maximum": 1.0, "default": 0.5, "description": "Coefficient of restitution e of the wall bounce-back (seed eq. 15)."},
              "bounce_distance": {"type": "number", "minimum": 0.0, "maximum": 1.0, "default": 0.25, "description": "Distance from a wall within which bounce-back acts, in units of dx."},
              "corner_ghosts": {"type": "boolean", "default": true, "description": "Point-mirrored ghost particles in the corners where two walls meet."},
              "hydrostatic_ghosts": {"type": "boolean", "default": false, "description": "Ghost pressure corrected by the body force across the wall (the paper copies the inner pressure, seed eq. 14)."},
              "density_diffusion": {"type": "number", "minimum": 0.0, "maximum": 1.0, "default": 0.0, "x-preset-defaults": {"paper": 0.0, "accurate": 0.0, "fast": 0.1}, "description": "delta of the delta-SPH density diffusion (Molteni & Colagrossi 2009); 0 = off, as in the paper. Default by preset: paper 0.0, accurate 0.0, fast 0.1."},
              "diffusion_form": {"type": "string", "enum": ["molteni_colagrossi", "fourtakas"], "default": "molteni_colagrossi", "x-preset-defaults": {"paper": "molteni_colagrossi", "accurate": "molteni_colagrossi", "fast": "fourtakas"}, "description": "Form of the density diffusion: \"molteni_colagrossi\" (every pair, the hydrostatic stratification diffused too) or \"fourtakas\" (fluid pairs less the hydrostatic density difference, Fourtakas et al. 2019). Default by preset: paper molteni_colagrossi, accurate molteni_colagrossi, fast fourtakas."},
              "local_sound_speed": {"type": "boolean", "default": false, "description": "With dt \"auto\": the acoustic criterion on the largest local sound speed c0 (rho / rho0)^((gamma - 1) / 2) of the last step instead of c0."},
              "artificial_viscosity": {"type": "number", "minimum": 0.0, "maximum": 10.0, "default": 0.0, "description": "alpha of Monaghan's (1992) artificial viscosity; 0 = off, as in the paper."},
              "max_density_deviation": {"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 10.0, "default": 0.25, "description": "|rho / rho0 - 1| beyond which a run stops as diverged."},
              "settle_time": {"type": "number", "minimum": 0.0, "maximum": 60.0, "default": 0.0, "x-preset-defaults": {"paper": 0.0, "accurate": 0.5, "fast": 0.5}, "description": "Damped settling of the liquid at rest before the record starts (Otter 1966, Underwood 1983); 0 = none, as in the paper. A preset's value is for the paper's tank and, unless given, scales with the depth's acoustic time, sqrt((h_l / 0.1 m) (200 / b_coefficient)). Unit: s. Default by preset: paper 0.0, accurate 0.5, fast 0.5."},
              "settle_damping_time": {"type": "number", "minimum": 0.0, "exclusiveMinimum": true, "maximum": 10.0, "default": 0.1, "description": "e-folding time of the velocity damping while settling; scaled as settle_time unless given. Unit: s."}
            }
          }
          # end of the generated numerics schema
        linear:
          type: object
          additionalProperties: false
          properties:
            damping_ratio: {type: number, default: 0.005}
            modes: {type: integer, default: 25}
        potential:
          type: object
          additionalProperties: false
          description: >-
            Settings of the fully nonlinear potential-flow model (model potential; Frandsen 2004,
            sigma-transformed finite differences with RK4; docs/potential.md). Unknown keys are
            rejected. The time step, from dt or from cfl, is shortened so that a whole number of
            steps fills output.interval.
          properties:
            cells_x: {type: integer, minimum: 4, maximum: 4000, default: 60, description: "Cells along the tank length."}
            cells_y: {type: integer, minimum: 2, maximum: 400, default: 15, description: "Cells across the depth in sigma = (z + h) / (h + eta)."}
            cfl: {type: number, minimum: 0, exclusiveMinimum: true, maximum: 0.9, default: 0.5, description: "dt = cfl dx / sqrt(g h). Not with dt."}
            dt: {type: number, minimum: 0, exclusiveMinimum: true, maximum: 1, description: "Time step in s. Not with cfl."}
            damping_ratio: {type: number, minimum: 0, maximum: 0.99, description: "First-mode damping ratio of the surface damping term; default the laminar boundary-layer estimate of the tank (THEORY.md section 4, 2-D)."}
        output:
          type: object
          additionalProperties: false
          properties:
            interval:
              type: number
              default: 0.01
              description: >-
                s between output samples. It does not change the run: samples read the state
                (with the variable step, interpolated linearly within the step), so two jobs
                that differ only here agree bit for bit at the times they share.
            force_window:
              type: number
              minimum: 0
              exclusiveMinimum: true
              maximum: 1
              description: >-
                s, SPH only: the force at a sample time t is the time average of the wall force
                over [t - force_window, t] (instantaneous WCSPH forces carry acoustic noise), and
                its peak is taken over every time step of that average. Default: 1.4 acoustic
                crossings of the depth, 0.01 s in the paper's tank (h_l = 0.1 m) times
                sqrt((h_l / 0.1 m) (200 / b_coefficient)), so that a Froude-scaled tank gives
                the same base shear in scaled units (0.05 s for 2.5 m of liquid).
            probes:
              type: array
              items:
                type: object
                required: [name, x]
                properties:
                  name: {type: string}
                  x: {type: number}
            pressure_probes:
              type: array
              description: >-
                Wall pressure gauges (docs/loads.md); none by default. `at` is the height above
                the bottom on a side wall, the distance from the left wall on the bottom and the
                roof. Names are unique (1-64 characters without / \ , " or control characters).
              items:
                type: object
                additionalProperties: false
                required: [name, wall, at]
                properties:
                  name: {type: string}
                  wall: {type: string, enum: [left, right, bottom, roof]}
                  at: {type: number, minimum: 0, description: "m along the wall."}
            snapshots:
              description: A list of times, or {"every", "start", "end"}.
              oneOf:
                - type: array
                  items: {type: number}
                - type: object
                  properties:
                    every: {type: number}
                    start: {type: number}
                    end: {type: number}
        ensemble:
          type: object
          additionalProperties: false
          required: [members]
          description: >-
            SPH (or auto when it runs SPH): run `members` members that differ only by a
            perturbation of the initial particle positions, uniform within 1e-6 of the spacing,
            drawn from the seed (member 0 unperturbed). They run on the cores the job may use;
            the result does not depend on how many. The result's `ensemble` holds the
            statistics of their peaks; the series stay member 0's, and the HDF5 file holds every
            member's probe and force series. Rejected with models linear and potential
            (deterministic).
          properties:
            members: {type: integer, minimum: 2, maximum: 64}
            seed:
              type: integer
              minimum: 0
              maximum: 9007199254740991
              default: 1
              description: Member k > 0 starts from perturbation seed seed * 64 + k.
      example:
        tank: {length: 0.4, breadth: 0.3, height: 0.4, fill_height: 0.1}
        excitation:
          record: {id: 0123456789abcdef0123456789abcdef}
          scale_to_pga: 0.2457
        numerics: {preset: paper}
        output:
          interval: 0.01
          probes: [{name: left, x: 0.01}, {name: right, x: 0.39}]
          snapshots: [4.0, 8.0]

    Result:
      type: object
      required: [status, model, time, probes, force, peaks, diagnostics, effective]
      properties:
        job: {type: string}
        status: {type: string, enum: [succeeded, diverged, out_of_range]}
        model: {type: string, enum: [sph, linear, potential]}
        model_choice: {type: string, nullable: true, description: "For model auto: which model ran and why."}
        reason: {type: string, nullable: true}
        end_time: {type: number, description: "s, the last simulated time."}
        effective: {type: object, additionalProperties: true}
        time:
          type: array
          items: {type: number}
          description: s, the output times.
        probes:
          type: object
          additionalProperties:
            type: object
            properties:
              x: {type: number, description: "m from the left wall."}
              elevation:
                type: array
                items: {type: number, nullable: true}
                description: m above the still level, one per time.
        force:
          type: array
          items: {type: number, nullable: true}
          description: >-
            N/m, horizontal force of the walls on the liquid per metre of breadth; for SPH the
            average over output.force_window before each time.
        pressure_probes:
          type: object
          description: One entry per output.pressure_probes gauge (docs/loads.md).
          additionalProperties:
            type: object
            properties:
              wall: {type: string, enum: [left, right, bottom, roof]}
              at: {type: number, description: "m along the wall."}
              pressure:
                type: array
                items: {type: number, nullable: true}
                description: Pa, gauge pressure (hydrostatic included), one per time.
        moment:
          type: object
          description: >-
            N m/m, overturning moments of the liquid's loads on the tank per metre of breadth
            about the centre line of the bottom, counter-clockwise positive (x right, y up): a
            tank accelerating toward +x sees a positive moment; zero at rest (docs/loads.md).
          properties:
            ebp:
              type: array
              items: {type: number, nullable: true}
              description: Side-wall pressures only (ACI 350.3 EBP), one per time.
            ibp:
              type: array
              items: {type: number, nullable: true}
              description: Side walls and bottom (ACI 350.3 IBP), one per time.
        roof_force:
          type: array
          items: {type: number, nullable: true}
          description: N/m, the liquid's force on the roof, upward positive, one per time.
        pressure_filter:
          type: string
          nullable: true
          description: How the model obtains the wall pressures (what is averaged, over what).
        peaks:
          type: object
          properties:
            pressure_probes:
              type: object
              additionalProperties:
                type: object
                properties:
                  max: {type: number}
                  t: {type: number}
            moment:
              type: object
              properties:
                ebp:
                  type: object
                  properties:
                    max_abs: {type: number}
                    t: {type: number}
                ibp:
                  type: object
                  properties:
                    max_abs: {type: number}
                    t: {type: number}
            roof_force:
              type: object
              properties:
                max: {type: number}
                t: {type: number}
            probes:
              type: object
              additionalProperties:
                type: object
                properties:
                  max: {type: number}
                  t_max: {type: number}
                  min: {type: number}
                  t_min: {type: number}
            force:
              type: object
              properties:
                max_abs: {type: number}
                t: {type: number}
        quality:
          nullable: true
          type: object
          description: >-
            SPH results: "ok" when every check holds, "suspect" otherwise (the run succeeded
            but broke a premise of the method; docs/quality.md). Null for the linear model and
            for runs that did not succeed.
          properties:
            verdict: {type: string, enum: [ok, suspect]}
            checks:
              type: array
              items:
                type: object
                properties:
                  name: {type: string, enum: [density_deviation, wave_height, particles_outside, energy_balance, lattice_noise, bounce_force, ensemble_error]}
                  value: {type: number}
                  limit: {type: number}
                  ok: {type: boolean}
                  why: {type: string, description: "What the limit is and where it comes from."}
        ensemble:
          nullable: true
          type: object
          description: >-
            Null without an ensemble. Statistics over the members that succeeded: sd is the
            sample standard deviation, p84 the 84th percentile interpolated between order
            statistics (Hyndman and Fan 1996, definition 7). When a member diverged the
            result's status is diverged with that member's reason.
          properties:
            members: {type: integer}
            seed: {type: integer}
            succeeded: {type: integer, description: "Members in the statistics."}
            peaks:
              type: object
              properties:
                probes:
                  type: object
                  additionalProperties:
                    type: object
                    properties:
                      max: {$ref: "#/components/schemas/EnsembleStats"}
                      min: {$ref: "#/components/schemas/EnsembleStats"}
                force:
                  type: object
                  properties:
                    max_abs: {$ref: "#/components/schemas/EnsembleStats"}
                moment:
                  type: object
                  description: Of the members' max |EBP| and max |IBP| moments (docs/loads.md).
                  properties:
                    ebp:
                      type: object
                      properties:
                        max_abs: {$ref: "#/components/schemas/EnsembleStats"}
                    ibp:
                      type: object
                      properties:
                        max_abs: {$ref: "#/components/schemas/EnsembleStats"}
            member_peaks:
              type: array
              items:
                type: object
                properties:
                  member: {type: integer}
                  status: {type: string, enum: [succeeded, diverged, cancelled]}
                  reason: {type: string, nullable: true}
                  end_time: {type: number}
                  probes:
                    type: object
                    additionalProperties:
                      type: object
                      properties:
                        max: {type: number}
                        t_max: {type: number}
                        min: {type: number}
                        t_min: {type: number}
                  force:
                    type: object
                    properties:
                      max_abs: {type: number}
                      t: {type: number}
                  moment:
                    type: object
                    properties:
                      ebp:
                        type: object
                        properties:
                          max_abs: {type: number}
                      ibp:
                        type: object
                        properties:
                          max_abs: {type: number}
        snapshots:
          type: array
          maxItems: 0
          items: {type: object}
          description: Always empty here; see /snapshots.
        snapshot_count: {type: integer}
        diagnostics:
          type: object
          properties:
            steps: {type: integer}
            wall_seconds: {type: number}
            max_density_deviation: {type: number}
            max_speed: {type: number}
            bounce_events: {type: integer}
            bounced_particles: {type: integer}
            bounced_repeatedly:
              type: integer
              description: >-
                SPH: particles reflected by the bounce-back (seed eq. 15) more than once per
                first-mode sloshing period on average (docs/quality.md).
            bounce_force_max_abs:
              type: number
              description: >-
                SPH, N/m: the largest |x-force of the bounce-back reflections on the liquid|,
                time-averaged as the base shear, which does not contain it (docs/quality.md).
            threads:
              type: integer
              description: >-
                SPH: the threads the steps ran on, 1 or 2 (a single run of fewer than 500
                particles stays on one: docs/performance.md, "Two threads").
            pairs_per_step:
              type: number
              description: >-
                SPH: the mean number of (fluid particle, neighbour) pairs closer than the
                support h at the samples, each fluid pair counted from both sides (the kernel
                evaluations of one pass of the pair loop).
            mass_initial: {type: number}
            mass_final: {type: number}
            kinetic_energy:
              type: array
              items: {type: number, nullable: true}
            potential_energy:
              type: array
              nullable: true
              description: >-
                SPH, J/m at each output time: sum m g y less its value at the first sample
                (null for the linear model). With elastic_energy and ground_work, the energy
                balance of docs/quality.md.
              items: {type: number, nullable: true}
            elastic_energy:
              type: array
              nullable: true
              description: >-
                SPH, J/m: the elastic energy of the Tait law, sum m e(rho), less its value at
                the first sample (null for the linear model).
              items: {type: number, nullable: true}
            ground_work:
              type: array
              nullable: true
              description: >-
                SPH, J/m: the work done on the liquid by the ground since the first sample,
                -integral a_g(t) sum m u dt in the tank's frame (null for the linear model).
              items: {type: number, nullable: true}
        links: {$ref: "#/components/schemas/JobLinks"}

    EnsembleStats:
      type: object
      properties:
        mean: {type: number}
        sd: {type: number}
        min: {type: number}
        max: {type: number}
        p84: {type: number}

    SnapshotList:
      type: object
      required: [job, count, snapshots]
      properties:
        job: {type: string}
        count: {type: integer}
        snapshots:
          type: array
          items:
            type: object
            required: [index, t, particles]
            properties:
              index: {type: integer}
              t: {type: number, description: "s"}
              particles: {type: integer}
              surface_points: {type: integer}
              link: {type: string}

    Snapshot:
      type: object
      required: [index, t, position, velocity, density, pressure, surface]
      properties:
        job: {type: string}
        index: {type: integer}
        t: {type: number, description: "s"}
        position:
          type: array
          description: m, [x, y] per particle.
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        velocity:
          type: array
          description: m/s relative to the tank, [u, v] per particle.
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}
        density:
          type: array
          description: kg/m^3 per particle.
          items: {type: number}
        pressure:
          type: array
          description: Pa (gauge) per particle.
          items: {type: number}
        surface:
          type: array
          description: m, the free-surface polyline from the left wall to the right.
          items: {type: array, items: {type: number}, minItems: 2, maxItems: 2}

    RecordSamples:
      type: object
      required: [id, npts, count, units, time, accel]
      properties:
        id: {type: string}
        npts: {type: integer, description: "Samples in the record."}
        count: {type: integer, description: "Samples returned."}
        units: {type: string, enum: [g]}
        pga_g: {type: number, description: "g, the record's peak absolute acceleration."}
        pga_time: {type: number, description: "s, its time."}
        time:
          type: array
          items: {type: number}
          description: s, increasing.
        accel:
          type: array
          items: {type: number}
          description: g, one per time.

    Frames:
      type: object
      required: [job, snapshot_count, count, particles, tank, quantum, range, frames]
      properties:
        job: {type: string}
        snapshot_count: {type: integer, description: "Snapshots the job has."}
        count: {type: integer, description: "Frames returned."}
        particles: {type: integer}
        tank:
          type: object
          nullable: true
          properties:
            length: {type: number, description: m}
            height: {type: number, description: m}
            fill_height: {type: number, description: m}
        quantum:
          type: object
          description: The rounding step of each kind of value (a power of ten).
          properties:
            position: {type: number, description: m}
            pressure: {type: number, description: Pa}
            speed: {type: number, description: m/s}
        range:
          type: object
          properties:
            pressure:
              type: array
              items: {type: number}
              minItems: 2
              maxItems: 2
              description: Pa, [smallest (at most 0), largest (at least 0)] over the frames.
            speed:
              type: array
              items: {type: number}
              minItems: 2
              maxItems: 2
              description: m/s, [0, largest] over the frames.
        frames:
          type: array
          items:
            type: object
            required: [index, t, position, pressure, speed, surface]
            properties:
              index: {type: integer, description: "The snapshot's index (/snapshots/{index})."}
              t: {type: number, description: s}
              position:
                type: array
                items: {type: number, nullable: true}
                description: m, x0, y0, x1, y1, ... (2 per particle).
              pressure:
                type: array
                items: {type: number, nullable: true}
                description: Pa (gauge), one per particle.
              speed:
                type: array
                items: {type: number, nullable: true}
                description: m/s, one per particle.
              surface:
                type: array
                items: {type: number}
                description: m, the free-surface polyline as x0, y0, x1, y1, ...
      example:
        job: 0123456789abcdef0123456789abcdef
        snapshot_count: 41
        count: 2
        particles: 2
        tank: {length: 0.4, height: 0.4, fill_height: 0.1}
        quantum: {position: 0.0001, pressure: 10, speed: 0.001}
        range: {pressure: [-450, 2270], speed: [0, 0.401]}
        frames:
          - {index: 0, t: 0.0, position: [0.0083, 0.0083, 0.025, 0.0083], pressure: [820, 810],
             speed: [0.0, 0.001], surface: [0.0, 0.1, 0.4, 0.1]}
          - {index: 40, t: 2.0, position: [0.0091, 0.0079, 0.0262, 0.0085], pressure: [900, 870],
             speed: [0.21, 0.19], surface: [0.0, 0.145, 0.4, 0.075]}
