openapi: 3.0.3
info:
  title: chuteflow
  version: 0.1.0
  description: |
    Simulation service for granular avalanches flowing around obstacles on rough slopes
    (depth-averaged model of Tregaskis, Johnson, Cui & Gray, J. Fluid Mech. 933, 2022),
    following the conventions of OGC API – Processes – Part 1: Core (1.0).

    Submit a scenario to `POST /processes/obstacle-flow/execution`, poll `GET /jobs/{jobId}`,
    then read `GET /jobs/{jobId}/results` and download fields. Errors are RFC 9457
    `application/problem+json` documents, those of requests the server cannot parse (400,
    414, 431) included. Any request may be answered `503` with `Retry-After` while the server
    has `CHUTEFLOW_MAX_CONNECTIONS` connections open.

    The execute request is OGC's: `inputs` (the scenario), `outputs` (which of `result`,
    `deposit` and `snapshots`, in which media type, by value or by reference), `response`
    (`raw`, the default, or `document`) and `subscriber` (callback URLs, to hosts on the
    server's `CHUTEFLOW_CALLBACK_HOSTS` only). The results are presented as it asked.

    Authentication: when the server runs with `CHUTEFLOW_TOKEN` set, creating and dismissing
    jobs require `Authorization: Bearer <token>`; all reads stay open. With
    `CHUTEFLOW_TOKENS_FILE` (named clients with roles) every route but `/`, `/conformance`,
    `/openapi.*`, `/health`, `/processes`, `/processes/{processId}` and the dashboard's files
    and settings needs a client's token (401 without); jobs and studies record their `owner`;
    a `reader` or `submitter` sees and dismisses only its own (others' are 404 no-such-job),
    a `reader` may not create or dismiss (403), an `admin` sees and dismisses everything.
  license:
    name: MIT OR Apache-2.0
servers:
  - url: /
tags:
  - name: service
  - name: processes
  - name: jobs
  - name: studies
  - name: dashboard
    description: The web dashboard served by the service (HTML, CSS, JavaScript) and its two JSON helpers.
paths:
  /:
    get:
      tags: [service]
      operationId: getLandingPage
      summary: Landing page with links
      description: |
        JSON for API clients. A client that prefers `text/html` to JSON (a web browser) is
        redirected to the dashboard (`303`, `Location: /dashboard`).
      responses:
        "200":
          description: Links to the API definition, conformance, processes and jobs.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/LandingPage" }
        "303":
          description: The client prefers HTML; the dashboard is at `/dashboard`.
          headers:
            Location:
              required: true
              schema: { type: string, enum: [/dashboard] }
        default: { $ref: "#/components/responses/Problem" }
  /conformance:
    get:
      tags: [service]
      operationId: getConformance
      summary: OGC conformance classes implemented
      responses:
        "200":
          description: Conformance classes.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Conformance" }
        default: { $ref: "#/components/responses/Problem" }
  /openapi.yaml:
    get:
      tags: [service]
      operationId: getOpenApi
      summary: This API definition (YAML)
      responses:
        "200":
          description: The OpenAPI document.
          content:
            application/vnd.oai.openapi;version=3.0:
              schema: { type: object, required: [openapi, paths] }
        default: { $ref: "#/components/responses/Problem" }
  /openapi.json:
    get:
      tags: [service]
      operationId: getOpenApiJson
      summary: This API definition (JSON)
      responses:
        "200":
          description: The OpenAPI document as JSON.
          content:
            application/vnd.oai.openapi+json;version=3.0:
              schema: { type: object, required: [openapi, paths] }
        default: { $ref: "#/components/responses/Problem" }
  /openapi.html:
    get:
      tags: [service]
      operationId: getOpenApiHtml
      summary: This API's operations (HTML)
      responses:
        "200":
          description: A page listing every operation, with links to the definition.
          content:
            text/html:
              schema: { type: string }
        default: { $ref: "#/components/responses/Problem" }
  /health:
    get:
      tags: [service]
      operationId: getHealth
      summary: Health check (database reachable, queue sizes)
      responses:
        "200":
          description: The service is up.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Health" }
        "503": { $ref: "#/components/responses/Unavailable" }
        default: { $ref: "#/components/responses/Problem" }
  /workers:
    get:
      tags: [service]
      operationId: getWorkers
      summary: The live worker processes (heartbeat within three renewal periods)
      description: >-
        Every process that solves jobs on this store (chuteflow serve with workers, and
        chuteflow worker on any machine) beats a heartbeat every CHUTEFLOW_LEASE_RENEW_S
        seconds; those heard from within three periods are listed, oldest first.
      responses:
        "200":
          description: The live workers.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/WorkerList" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "503": { $ref: "#/components/responses/Unavailable" }
        default: { $ref: "#/components/responses/Problem" }
  /metrics:
    get:
      tags: [service]
      operationId: getMetrics
      summary: The fleet's metrics in the Prometheus text format
      description: >-
        Read from the shared store at each scrape (any API process answers for the whole
        fleet): chuteflow_jobs{status}, chuteflow_queue_depth{group} (queued jobs per
        fairness group, what an autoscaler scales the workers on), chuteflow_running_jobs,
        chuteflow_live_workers, chuteflow_worker_heartbeat_age_seconds{worker}; and this
        process's chuteflow_http_request_duration_seconds{method,route,status}. Readable like
        the other reads (a token of any role with CHUTEFLOW_TOKENS_FILE).
      responses:
        "200":
          description: The metrics.
          content:
            text/plain:
              schema: { type: string }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        "503": { $ref: "#/components/responses/Unavailable" }
        default: { $ref: "#/components/responses/Problem" }
  /processes:
    get:
      tags: [processes]
      operationId: getProcesses
      summary: The processes offered (one, obstacle-flow)
      parameters:
        - name: limit
          in: query
          description: Page size (the one process fits any page).
          required: false
          schema: { type: integer, minimum: 1, maximum: 10000, default: 10 }
        - $ref: "#/components/parameters/f"
      responses:
        "200":
          description: Process summaries.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/ProcessList" }
        "400": { $ref: "#/components/responses/BadRequest" }
        default: { $ref: "#/components/responses/Problem" }
  /processes/{processId}:
    parameters:
      - $ref: "#/components/parameters/processId"
    get:
      tags: [processes]
      operationId: getProcessDescription
      summary: Description of the obstacle-flow process, its inputs and outputs
      description: The inputs are the members of the Scenario schema of this document.
      responses:
        "200":
          description: Process description.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/ProcessDescription" }
        "404": { $ref: "#/components/responses/NoSuchProcess" }
        default: { $ref: "#/components/responses/Problem" }
  /processes/{processId}/execution:
    parameters:
      - $ref: "#/components/parameters/processId"
    post:
      tags: [processes]
      operationId: execute
      summary: Create a job (asynchronous execution)
      description: |
        Validates the execute request, queues a job and answers `201 Created` with its
        status; the job row is committed before the response. The process executes
        asynchronously only, whatever `Prefer` asks.
      security:
        - bearerAuth: []
      parameters:
        - name: Prefer
          in: header
          description: "RFC 7240 preferences; `respond-async` is acknowledged with `Preference-Applied`, others are ignored."
          required: false
          schema: { type: string }
        - $ref: "#/components/parameters/strict"
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/ExecuteRequest" }
            example:
              inputs:
                name: quick
                domain: { length_m: 0.6, width_m: 0.2, cells_x: 48, cells_y: 16 }
                obstacles:
                  - { type: rectangle, front_x_m: 0.2, center_y_m: 0.0, length_m: 0.03, width_m: 0.08 }
                schedule: { end_time_s: 0.5, drain_start_s: null, snapshot_interval_s: 0.25 }
                numerics: { max_time_step_s: null }
      responses:
        "201":
          description: The job was created and queued.
          headers:
            Location:
              description: The job's status URL, `/jobs/{jobId}`.
              required: true
              schema: { type: string }
            Preference-Applied:
              description: "`respond-async` when the request's `Prefer` header asked for it."
              required: false
              schema: { type: string, enum: [respond-async] }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StatusInfo" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "404": { $ref: "#/components/responses/NoSuchProcess" }
        "413": { $ref: "#/components/responses/PayloadTooLarge" }
        "415": { $ref: "#/components/responses/UnsupportedMediaType" }
        "422": { $ref: "#/components/responses/InvalidScenario" }
        "503": { $ref: "#/components/responses/QueueFull" }
        default: { $ref: "#/components/responses/Problem" }
  /scenarios/validate:
    post:
      tags: [processes]
      operationId: validateScenario
      summary: Dry run; derived inflow, theory predictions, resolution, warnings and a cost estimate
      parameters:
        - $ref: "#/components/parameters/strict"
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/ExecuteRequest" }
      responses:
        "200":
          description: The scenario is valid.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/ValidationReport" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "413": { $ref: "#/components/responses/PayloadTooLarge" }
        "415": { $ref: "#/components/responses/UnsupportedMediaType" }
        "422": { $ref: "#/components/responses/InvalidScenario" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs:
    get:
      tags: [jobs]
      operationId: getJobs
      summary: Jobs, newest first, with cursor paging
      description: |
        The OGC job list. List parameters are comma-separated, or repeated
        (`status=running&status=accepted`); filters combine with AND.
      parameters:
        - name: status
          in: query
          description: Only jobs with one of these statuses.
          required: false
          style: form
          explode: false
          schema:
            type: array
            minItems: 1
            items: { $ref: "#/components/schemas/JobStatus" }
        - name: processID
          in: query
          description: Only jobs of one of these processes.
          required: false
          style: form
          explode: false
          schema:
            type: array
            minItems: 1
            items: { type: string, minLength: 1, pattern: "^[^,]+$" }
        - name: type
          in: query
          description: Only jobs of one of these types (every job here is `process`; other types select none).
          required: false
          style: form
          explode: false
          schema:
            type: array
            minItems: 1
            items: { type: string, minLength: 1, pattern: "^[^,]+$" }
        - name: datetime
          in: query
          description: |
            Only jobs created at this RFC 3339 instant or within this interval,
            `start/end` with `..` (or nothing) for an open end; bounds inclusive.
          required: false
          schema:
            type: string
            pattern: "^(?:(?:[0-9]{4}-(?:0[1-9]|1[0-2])-(?:0[1-9]|1[0-9]|2[0-8])T(?:[01][0-9]|2[0-3]):[0-5][0-9]:[0-5][0-9](?:[.][0-9]{1,9})?(?:Z|[+-](?:[01][0-9]|2[0-3]):[0-5][0-9]))|(?:[0-9]{4}-(?:0[1-9]|1[0-2])-(?:0[1-9]|1[0-9]|2[0-8])T(?:[01][0-9]|2[0-3]):[0-5][0-9]:[0-5][0-9](?:[.][0-9]{1,9})?(?:Z|[+-](?:[01][0-9]|2[0-3]):[0-5][0-9]))/(?:[0-9]{4}-(?:0[1-9]|1[0-2])-(?:0[1-9]|1[0-9]|2[0-8])T(?:[01][0-9]|2[0-3]):[0-5][0-9]:[0-5][0-9](?:[.][0-9]{1,9})?(?:Z|[+-](?:[01][0-9]|2[0-3]):[0-5][0-9]))|(?:[.][.])?/(?:[0-9]{4}-(?:0[1-9]|1[0-2])-(?:0[1-9]|1[0-9]|2[0-8])T(?:[01][0-9]|2[0-3]):[0-5][0-9]:[0-5][0-9](?:[.][0-9]{1,9})?(?:Z|[+-](?:[01][0-9]|2[0-3]):[0-5][0-9]))|(?:[0-9]{4}-(?:0[1-9]|1[0-2])-(?:0[1-9]|1[0-9]|2[0-8])T(?:[01][0-9]|2[0-3]):[0-5][0-9]:[0-5][0-9](?:[.][0-9]{1,9})?(?:Z|[+-](?:[01][0-9]|2[0-3]):[0-5][0-9]))/(?:[.][.])?)$"
        - name: minDuration
          in: query
          description: Only jobs that ran at least this many seconds (finished, or now while running, minus started; jobs that have not started are left out).
          required: false
          schema: { type: integer, minimum: 0, maximum: 4294967295 }
        - name: maxDuration
          in: query
          description: Only jobs that ran at most this many seconds (as minDuration).
          required: false
          schema: { type: integer, minimum: 0, maximum: 4294967295 }
        - name: owner
          in: query
          description: Only jobs of this client (a name of CHUTEFLOW_TOKENS_FILE). A non-admin client's list holds its own jobs only, whatever this says.
          required: false
          schema: { type: string, minLength: 1 }
        - $ref: "#/components/parameters/f"
        - name: limit
          in: query
          description: Page size.
          required: false
          schema: { type: integer, minimum: 1, maximum: 1000, default: 100 }
        - name: cursor
          in: query
          description: Opaque position from the `next` link of the previous page.
          required: false
          schema: { type: integer, minimum: 1, maximum: 9223372036854775807 }
      responses:
        "200":
          description: One page of jobs; a `next` link when more follow.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/JobList" }
        "400": { $ref: "#/components/responses/BadRequest" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getStatus
      summary: Status of a job
      responses:
        "200":
          description: The job's statusInfo.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StatusInfo" }
        "404": { $ref: "#/components/responses/NoSuchJob" }
        default: { $ref: "#/components/responses/Problem" }
    delete:
      tags: [jobs]
      operationId: dismiss
      summary: Dismiss a job
      description: |
        Cancels a queued or running job (the solver stops within a second), or removes the
        result, fields and time series of a finished one. The job stays listed with status
        `dismissed`.
      security:
        - bearerAuth: []
      responses:
        "200":
          description: The job's statusInfo, status `dismissed`.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StatusInfo" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "404": { $ref: "#/components/responses/NoSuchJob" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/results:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getResult
      summary: The outputs of a successful job, as its execute request asked
      description: |
        With `response: document`, a JSON document mapping each requested output id to a
        qualified value (`{"mediaType", "value"}`; binary values base64 with `"encoding":
        "base64"`) or, by reference, a link `{"href", "type"}`. With `response: raw` (the
        default): one output by value is answered as itself in its media type (the deposit
        with its X-Array headers); outputs all by reference are `204` with one `Link` header
        each (`rel="item"`, `title` the output id); otherwise `multipart/related`, one part per
        output with `Content-ID: <id>` (by reference: an empty part with `Content-Location`).
      responses:
        "200":
          description: The requested outputs.
          headers:
            X-Array-Shape: { $ref: "#/components/headers/OptionalArrayShape" }
          content:
            application/json:
              schema:
                anyOf:
                  - $ref: "#/components/schemas/ResultsDocument"
                  - $ref: "#/components/schemas/Result"
                  - $ref: "#/components/schemas/SnapshotList"
            application/x-npy:
              schema: { type: string, format: binary }
            application/octet-stream:
              schema: { type: string, format: binary }
            image/png:
              schema: { type: string, format: binary }
            text/plain:
              schema: { type: string }
            "image/tiff; application=geotiff":
              schema: { type: string, format: binary }
            application/zip:
              schema: { type: string, format: binary }
            multipart/related:
              schema: { type: string, format: binary }
        "204":
          description: Every requested output is by reference (raw response).
          headers:
            Link:
              description: One link per output, `<href>; rel="item"; type="..."; title="<output id>"`.
              required: true
              schema: { type: string }
        "404": { $ref: "#/components/responses/NotReady" }
        "409": { $ref: "#/components/responses/JobFailed" }
        "503": { $ref: "#/components/responses/Busy" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/results/result:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getResultOutput
      summary: The result output of a successful job (the result groups, with links to the field downloads)
      responses:
        "200":
          description: The result groups.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Result" }
        "404": { $ref: "#/components/responses/NotReady" }
        "409": { $ref: "#/components/responses/JobFailed" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/results/deposit:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getDeposit
      summary: A field of the final deposit (the deposit output is its h)
      parameters:
        - name: field
          in: query
          required: false
          schema: { $ref: "#/components/schemas/FieldName" }
        - $ref: "#/components/parameters/fieldFormat"
        - $ref: "#/components/parameters/pictureStyle"
        - $ref: "#/components/parameters/vmin"
        - $ref: "#/components/parameters/vmax"
        - $ref: "#/components/parameters/pictureScale"
        - $ref: "#/components/parameters/fieldGrid"
      responses:
        "200": { $ref: "#/components/responses/Field" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotReady" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        "503": { $ref: "#/components/responses/Busy" }
        "409": { $ref: "#/components/responses/JobFailed" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/results/peak:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getPeakField
      summary: A peak field of the run (maxima over every step at every cell)
      description: >-
        `h` the largest thickness (m), `speed` the largest speed |u| where the cell held at
        least one grain diameter (m/s), `pressure` the largest dynamic pressure ρ|u|² (Pa, ρ the
        material's bulk density), and `time_h`, `time_speed`, `time_pressure` when each
        occurred (s; the pressure peaks with the speed). Every step counts, so no peak between
        snapshots is missed.
      parameters:
        - name: field
          in: query
          required: false
          schema: { $ref: "#/components/schemas/PeakFieldName" }
        - $ref: "#/components/parameters/fieldFormat"
        - $ref: "#/components/parameters/fieldGrid"
      responses:
        "200": { $ref: "#/components/responses/Field" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NotReady" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        "503": { $ref: "#/components/responses/Busy" }
        "409": { $ref: "#/components/responses/JobFailed" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/timeseries:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getTimeSeries
      summary: Diagnostics time series (sampled at the snapshot interval; grows while running)
      responses:
        "200":
          description: "The samples, as JSON or as CSV (`Accept: text/csv`)."
          content:
            application/json:
              schema: { $ref: "#/components/schemas/TimeSeries" }
            text/csv:
              schema: { type: string }
        "404": { $ref: "#/components/responses/NoSuchJob" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/snapshots:
    parameters:
      - $ref: "#/components/parameters/jobId"
    get:
      tags: [jobs]
      operationId: getSnapshots
      summary: Stored snapshots (grows while running)
      responses:
        "200":
          description: Snapshot index.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/SnapshotList" }
        "404": { $ref: "#/components/responses/NoSuchJob" }
        default: { $ref: "#/components/responses/Problem" }
  /jobs/{jobId}/snapshots/{index}/{field}:
    parameters:
      - $ref: "#/components/parameters/jobId"
      - name: index
        in: path
        required: true
        schema: { type: integer, minimum: 0, maximum: 9223372036854775807 }
      - name: field
        in: path
        required: true
        schema: { $ref: "#/components/schemas/FieldName" }
    get:
      tags: [jobs]
      operationId: getSnapshotField
      summary: A field of a stored snapshot
      parameters:
        - $ref: "#/components/parameters/fieldFormat"
        - $ref: "#/components/parameters/pictureStyle"
        - $ref: "#/components/parameters/vmin"
        - $ref: "#/components/parameters/vmax"
        - $ref: "#/components/parameters/pictureScale"
        - $ref: "#/components/parameters/fieldGrid"
      responses:
        "200": { $ref: "#/components/responses/Field" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NoSuchJob" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        "503": { $ref: "#/components/responses/Busy" }
        default: { $ref: "#/components/responses/Problem" }

  /studies:
    post:
      tags: [studies]
      operationId: createStudy
      summary: Create a design study (many member jobs)
      description: |
        Builds every member (`base` with `vary` axes combined as a `grid` or `zip`, or an
        explicit `members` list), validates each against this server's limits, and queues
        them as ordinary jobs in one transaction. A member whose scenario equals that of a
        successful job reuses its results (`reused: true`). `422` names each problem with a
        pointer into the study body (e.g. `/vary/1/values/2`).
      security:
        - bearerAuth: []
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/StudyRequest" }
      responses:
        "201":
          description: The study was created and its members queued.
          headers:
            Location:
              description: The study's status URL, `/studies/{studyId}`.
              required: true
              schema: { type: string }
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyInfo" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "413": { $ref: "#/components/responses/PayloadTooLarge" }
        "415": { $ref: "#/components/responses/UnsupportedMediaType" }
        "422": { $ref: "#/components/responses/InvalidStudy" }
        default: { $ref: "#/components/responses/Problem" }
    get:
      tags: [studies]
      operationId: getStudies
      summary: Studies, newest first, with cursor paging
      parameters:
        - name: limit
          in: query
          required: false
          schema: { type: integer, minimum: 1, maximum: 1000, default: 100 }
        - name: cursor
          in: query
          required: false
          schema: { type: integer, minimum: 1, maximum: 9223372036854775807 }
      responses:
        "200":
          description: One page of studies; a `next` link when more follow.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyList" }
        "400": { $ref: "#/components/responses/BadRequest" }
        default: { $ref: "#/components/responses/Problem" }
  /studies/validate:
    post:
      tags: [studies]
      operationId: validateStudy
      summary: Check a study without queueing it
      requestBody:
        required: true
        content:
          application/json:
            schema: { $ref: "#/components/schemas/StudyRequest" }
      responses:
        "200":
          description: The study is valid; its members' varied values and estimated cost.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyValidation" }
        "400": { $ref: "#/components/responses/BadRequest" }
        "413": { $ref: "#/components/responses/PayloadTooLarge" }
        "415": { $ref: "#/components/responses/UnsupportedMediaType" }
        "422": { $ref: "#/components/responses/InvalidStudy" }
        default: { $ref: "#/components/responses/Problem" }
  /studies/{studyId}:
    parameters:
      - $ref: "#/components/parameters/studyId"
    get:
      tags: [studies]
      operationId: getStudy
      summary: Status of a study and its members
      responses:
        "200":
          description: The study's status.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyInfo" }
        "404": { $ref: "#/components/responses/NoSuchStudy" }
        default: { $ref: "#/components/responses/Problem" }
    delete:
      tags: [studies]
      operationId: dismissStudy
      summary: Dismiss a study and every member
      security:
        - bearerAuth: []
      responses:
        "200":
          description: The study's status, `dismissed`.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyInfo" }
        "401": { $ref: "#/components/responses/Unauthorized" }
        "403": { $ref: "#/components/responses/Forbidden" }
        "404": { $ref: "#/components/responses/NoSuchStudy" }
        default: { $ref: "#/components/responses/Problem" }
  /studies/{studyId}/results:
    parameters:
      - $ref: "#/components/parameters/studyId"
    get:
      tags: [studies]
      operationId: getStudyResults
      summary: The results table of a study (partial while it runs)
      description: |
        One row per member: index, job id, status, the varied values (columns named by their
        pointers), the steady and deposit metrics beside the paper's predictions (7.16),
        (7.23), (8.8) and the simulated/theory ratios, the (7.23) length in cells
        (`dead_zone_cells`), the wall time, when some member ran with
        numerics.convergence_levels 2 or 3 the grid convergence indices `gci_dead_zone_length`,
        `gci_vacuum_length`, `gci_stagnation_thickness`, `gci_deposit_far_field_thickness`,
        `gci_force_x`, `gci_peak_force`, `gci_run_up` (fractions, 0.05 = 5 %; the first
        obstacle's loads; empty for members without levels), `warnings` (the codes of the
        member's warnings, space-separated; docs/warnings.md) and `reused`. JSON (columns + rows),
        CSV (`Accept: text/csv`) or an XLSX workbook (`Accept:
        application/vnd.openxmlformats-officedocument.spreadsheetml.sheet`): the same cells,
        numbers as numbers, headers with names and units, and a `provenance` sheet (version,
        git revision, settings, each column's header, name and units). `f` overrides `Accept`.
      parameters:
        - name: f
          in: query
          required: false
          description: "The format, overriding `Accept`: `json`, `csv` or `xlsx`."
          schema: { type: string, enum: [json, csv, xlsx] }
      responses:
        "200":
          description: The table.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/StudyTable" }
            text/csv:
              schema: { type: string }
            application/vnd.openxmlformats-officedocument.spreadsheetml.sheet:
              schema: { type: string, format: binary }
        "404": { $ref: "#/components/responses/NoSuchStudy" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        default: { $ref: "#/components/responses/Problem" }
  /studies/{studyId}/report:
    parameters:
      - $ref: "#/components/parameters/studyId"
    get:
      tags: [studies]
      operationId: getStudyReport
      summary: The study's report, a self-contained print-ready HTML page
      description: |
        The question (base scenario, varied parameters or the search's target and answer),
        the results table with units, the plots (embedded PNGs), each member's warnings and
        grid-convergence figures, the theory compared with and where it does not apply, and
        the provenance that reproduces it (version, git revision, CPU level, settings, each
        member's canonical scenario SHA-256). Nothing is fetched from elsewhere; it prints to
        PDF from a browser with a page break before each section. Partial while the study runs.
      responses:
        "200":
          description: The report.
          content:
            text/html:
              schema: { type: string }
        "404": { $ref: "#/components/responses/NoSuchStudy" }
        default: { $ref: "#/components/responses/Problem" }
  /studies/{studyId}/plots/{name}:
    parameters:
      - $ref: "#/components/parameters/studyId"
      - name: name
        in: path
        required: true
        schema:
          type: string
          enum: [dead-zone-collapse, vacuum, vacuum-froude, metric-vs-parameter, deposits]
      - name: format
        in: query
        required: false
        schema: { type: string, enum: [svg, png] }
      - name: metric
        in: query
        required: false
        description: With metric-vs-parameter, a column of the results table.
        schema: { type: string }
      - name: parameter
        in: query
        required: false
        description: With metric-vs-parameter, a varied pointer (a column of the results table).
        schema: { type: string }
    get:
      tags: [studies]
      operationId: getStudyPlot
      summary: A figure of a study (SVG or PNG)
      responses:
        "200":
          description: The figure, by `?format=` or the `Accept` header.
          content:
            image/svg+xml:
              schema: { type: string }
            image/png:
              schema: { type: string, format: binary }
        "400": { $ref: "#/components/responses/BadRequest" }
        "404": { $ref: "#/components/responses/NoSuchStudy" }
        "406": { $ref: "#/components/responses/NotAcceptable" }
        default: { $ref: "#/components/responses/Problem" }
  /dashboard:
    get:
      tags: [dashboard]
      operationId: getDashboard
      summary: The web dashboard (a single page; its views are hash routes such as `#/jobs/{jobId}`)
      responses:
        "200":
          description: The dashboard's HTML page.
          content:
            text/html:
              schema: { type: string }
        "304": { description: Not modified (the `If-None-Match` ETag matches). }
        default: { $ref: "#/components/responses/Problem" }
  /dashboard/:
    get:
      tags: [dashboard]
      operationId: getDashboardSlash
      summary: A permanent redirect to /dashboard
      responses:
        "308":
          description: To `/dashboard`.
          headers:
            Location:
              required: true
              schema: { type: string, enum: [/dashboard] }
        default: { $ref: "#/components/responses/Problem" }
  /dashboard/{asset}:
    parameters:
      - name: asset
        in: path
        required: true
        description: A file of the dashboard (scripts, style sheet, icon), embedded in the binary.
        schema:
          type: string
          enum: [index.html, style.css, favicon.svg, app.js, api.js, util.js, colormap.js, field_viewer.js,
                 field_controls.js, plots.js, jobs_page.js, job_page.js, job_results.js, scenario_view.js,
                 studies_page.js, study_page.js, compare.js, forms.js, study_search_form.js, scenario_form.js]
    get:
      tags: [dashboard]
      operationId: getDashboardAsset
      summary: A file of the dashboard
      responses:
        "200":
          description: The file.
          content:
            text/html:
              schema: { type: string }
            text/javascript:
              schema: { type: string }
            text/css:
              schema: { type: string }
            image/svg+xml:
              schema: { type: string }
        "304": { description: Not modified (the `If-None-Match` ETag matches). }
        "404": { $ref: "#/components/responses/NotFound" }
        default: { $ref: "#/components/responses/Problem" }
  /dashboard/api/config:
    get:
      tags: [dashboard]
      operationId: getDashboardConfig
      summary: What the dashboard needs to know about this server (limits, token, studies, example scenarios)
      responses:
        "200":
          description: The server's capabilities for the dashboard.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/DashboardConfig" }
        default: { $ref: "#/components/responses/Problem" }
  /dashboard/api/scenarios:
    get:
      tags: [dashboard]
      operationId: getDashboardScenarios
      summary: The stored scenarios of the jobs asked for (names, grids and obstacles for the dashboard)
      parameters:
        - name: ids
          in: query
          required: true
          description: 1 to 100 job ids, comma-separated. Unknown ids are left out of the answer.
          style: form
          explode: false
          schema:
            type: array
            minItems: 1
            maxItems: 100
            items: { type: string, format: uuid }
      responses:
        "200":
          description: The normalised scenario of each known job, by job id.
          content:
            application/json:
              schema:
                type: object
                required: [scenarios, grain_free_below_m]
                properties:
                  scenarios:
                    type: object
                    additionalProperties: { $ref: "#/components/schemas/Scenario" }
                  grain_free_below_m:
                    type: object
                    description: "By job id: the thickness (m) below which a cell is drawn grain-free, one grain diameter of the job's material (what the server's PNG figures use)."
                    additionalProperties: { type: number, minimum: 0, exclusiveMinimum: true }
        "400": { $ref: "#/components/responses/BadRequest" }
        default: { $ref: "#/components/responses/Problem" }

components:
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: |
        Required for creating and dismissing when the server has CHUTEFLOW_TOKEN set; with
        CHUTEFLOW_TOKENS_FILE required on every route but the open ones (a client's token).
  parameters:
    strict:
      name: strict
      in: query
      required: false
      description: |
        Refuse a valid scenario for its warnings (docs/warnings.md) with `422` problem+json of
        type `urn:chuteflow:problem:strict-warnings`: `true` for any warning, a comma-separated
        list of codes for those only (`under_resolved_dead_zone,thin_inflow`), `false` (the
        default) for none. An unknown code is a `400`.
      schema:
        type: string
        pattern: "^(true|false|(under_resolved_dead_zone|under_resolved_vacuum|thin_inflow|open_vacuum|high_gci|obstacle_finer_than_cell|search_tolerance_finer_than_cell|not_steady)(,(under_resolved_dead_zone|under_resolved_vacuum|thin_inflow|open_vacuum|high_gci|obstacle_finer_than_cell|search_tolerance_finer_than_cell|not_steady))*)$"
    jobId:
      name: jobId
      in: path
      required: true
      schema: { type: string, format: uuid }
    studyId:
      name: studyId
      in: path
      required: true
      schema: { type: string, format: uuid }
    processId:
      name: processId
      in: path
      required: true
      description: The process; this service offers one, `obstacle-flow` (others are 404 no-such-process).
      schema: { type: string, enum: [obstacle-flow] }
    f:
      name: f
      in: query
      required: false
      description: Response format; JSON only.
      schema: { type: string, enum: [json] }
    fieldFormat:
      name: f
      in: query
      required: false
      description: "The media type, overriding `Accept`: `npy` (application/x-npy), `f32` (application/octet-stream), `png` (image/png), `asc` (ESRI ASCII grid, text/plain), `tiff` (GeoTIFF, image/tiff; application=geotiff) or `npz` (NumPy .npz with x, y coordinates, application/zip)."
      schema: { type: string, enum: [npy, f32, png, asc, tiff, npz] }
    pictureStyle:
      name: style
      in: query
      required: false
      description: "PNG only: `figure` (the default: axes in metres, colour bar with units, title with the field and time, obstacle outline, grain-free cells hatched light grey) or `bare` (one pixel a cell, or `scale` × `scale`, for programs). Another value is 400."
      schema: { type: string, enum: [figure, bare] }
    vmin:
      name: vmin
      in: query
      required: false
      description: "PNG only: the value at the foot of the colour map (SI units of the field), so that pictures compare; default the field's own (0 for h, −max|u| for velocities). Must be finite and below vmax (the given or the automatic one), else 400. Written, with vmax, units and field, into the PNG's tEXt chunks. Ignored for the 0/1 static field."
      schema: { type: number }
    vmax:
      name: vmax
      in: query
      required: false
      description: "PNG only: the value at the head of the colour map; default the field's maximum (max|u| for velocities). Must be finite and above vmin, else 400."
      schema: { type: number }
    pictureScale:
      name: scale
      in: query
      required: false
      description: "PNG only: pixels a cell side, 1 to 16. The field's drawing may be at most 4096 pixels a side (a bare image at one pixel a cell always works); larger is 400. Default: a figure about 1100 pixels wide (downsampled for grids over 4096 cells long), a bare image one pixel a cell."
      schema: { type: integer, minimum: 1, maximum: 16 }
    fieldGrid:
      name: grid
      in: query
      required: false
      description: "The grid the field is given on, in every format: `base` (the default: the scenario's cells_y × cells_x grid; under a refinement patch each base cell is the mean of its fine cells; the bytes a download gave before refinement) or `finest` (a refined run's uniform finest grid, ratio × cells_y by ratio × cells_x: each patch's fine cells, and each base cell elsewhere copied into its ratio × ratio fine cells; the headers, the GeoTIFF's pixel scale and the ESRI ASCII cellsize give the fine cell size; a PNG draws it at fine resolution). For a uniform run `finest` is `base`, byte for byte. Where the patches lie: `patches` of the snapshot list and of the result. A figure outlines the patches (dashed) on either grid. A `finest` download of a refined run is composed on read and encoded whole, so it takes one of the whole-field permits (503 when none is free). Another value is 400."
      schema: { type: string, enum: [base, finest], default: base }
  headers:
    ArrayShape:
      description: "`rows,cols` = `cells_y,cells_x`."
      required: true
      schema: { type: string, pattern: "^[0-9]+,[0-9]+$" }
    OptionalArrayShape:
      description: "With a field (the deposit output raw): `rows,cols` = `cells_y,cells_x`, beside X-Array-Dtype, X-Grid-Spacing and X-Grid-Origin."
      required: false
      schema: { type: string, pattern: "^[0-9]+,[0-9]+$" }
    ArrayDtype:
      description: Always `<f4` (little-endian float32).
      required: true
      schema: { type: string, enum: ["<f4"] }
    GridSpacing:
      description: "`dx,dy`: cell sizes (m) along x (downslope) and y (cross-slope)."
      required: true
      schema: { type: string }
    GridOrigin:
      description: "`x0,y0`: centre of the first cell (row 0, column 0) in metres; y = 0 is the centre line."
      required: true
      schema: { type: string }
  responses:
    Field:
      description: |
        The field as NPY 1.0 (`<f4`, C order, shape [cells_y, cells_x]; the default), raw
        little-endian float32 in the same order, a PNG (a figure by default, `style=bare` one
        pixel a cell; obstacle grey, grain-free light grey), an ESRI ASCII grid (header
        ncols, nrows, xllcorner, yllcorner, cellsize — `dx`/`dy` lines for non-square cells —,
        NODATA_value; the northernmost row first; exact values), a GeoTIFF (float32, largest
        y first; the band's description and unit in GDAL_METADATA, no data NaN in
        GDAL_NODATA; ModelPixelScale and ModelTiepoint in the local frame, or with the
        scenario's `georeference` its EPSG code and the rotation in ModelTransformation) or an
        .npz (the field under its name with 1-D `x`, `y` cell centres), by the `Accept` header
        or `f`. The local frame: x downslope from the inflow edge, y across from the centre
        line, metres along the slope. With a georeference the ESRI ASCII grid is in map
        coordinates for an azimuth of 0, 90, 180 or 270°; at any other the grid would need a
        rotation the format lacks, and the answer is 406 (the detail points to the GeoTIFF). Velocities u, v in m/s, thickness h in m, static 1 where the
        material is at rest and 0 elsewhere.
      headers:
        X-Array-Shape: { $ref: "#/components/headers/ArrayShape" }
        X-Array-Dtype: { $ref: "#/components/headers/ArrayDtype" }
        X-Grid-Spacing: { $ref: "#/components/headers/GridSpacing" }
        X-Grid-Origin: { $ref: "#/components/headers/GridOrigin" }
        Content-Disposition:
          description: "`inline` for a PNG (a browser shows it), `attachment` otherwise; the file name ends in the format's short name (`.npy`, `.f32`, `.png`, `.asc`, `.tiff`, `.npz`)."
          required: true
          schema: { type: string }
      content:
        application/x-npy:
          schema: { type: string, format: binary }
        application/octet-stream:
          schema: { type: string, format: binary }
        image/png:
          schema: { type: string, format: binary }
        text/plain:
          schema: { type: string }
        "image/tiff; application=geotiff":
          schema: { type: string, format: binary }
        application/zip:
          schema: { type: string, format: binary }
    Problem:
      description: An error (RFC 9457 problem details).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    BadRequest:
      description: Malformed JSON or invalid query parameters.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Forbidden:
      description: The client's role does not allow this (a `reader` creating or dismissing).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Unauthorized:
      description: A token is configured and the request lacks it or has a wrong one.
      headers:
        WWW-Authenticate:
          required: true
          schema: { type: string }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NotFound:
      description: No such resource.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NoSuchJob:
      description: No such job, or it was dismissed (type `.../no-such-job`), or no such snapshot or field.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NoSuchProcess:
      description: No such process (type `http://www.opengis.net/def/exceptions/ogcapi-processes-1/1.0/no-such-process`).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NotReady:
      description: |
        No such job or the job was dismissed (type `.../no-such-job`), or the job is still
        queued or running (type `.../result-not-ready`).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    JobFailed:
      description: The job failed; `detail` says why (type `urn:chuteflow:problem:job-failed`).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    NotAcceptable:
      description: None of the offered media types is acceptable (or, for a field, an ESRI ASCII grid of a scenario whose georeference rotates the grid against the map).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    PayloadTooLarge:
      description: The body exceeds CHUTEFLOW_MAX_BODY_BYTES.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    UnsupportedMediaType:
      description: The body is not `application/json`.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    InvalidScenario:
      description: |
        The execute request is invalid: the scenario is invalid or exceeds this server's
        limits (cells, snapshots; type `urn:chuteflow:problem:invalid-scenario`), has warnings
        that `?strict=` refuses (type `urn:chuteflow:problem:strict-warnings`, each error's
        reason starting with the warning's code), or its
        `outputs`, `response` or `subscriber` are (type `urn:chuteflow:problem:invalid-request`,
        e.g. a callback host not on CHUTEFLOW_CALLBACK_HOSTS). `errors` names every problem by
        its JSON pointer in the request body (`/inputs/...`, `/subscriber/successUri`, ...).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/ValidationProblem" }
    NoSuchStudy:
      description: No such study, no such plot, or no such field.
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    InvalidStudy:
      description: |
        The study is invalid or exceeds this server's limits; `errors` names every problem by
        its JSON pointer in the study body (`/vary/0/values/2`, `/members/3/slope_deg`, ...).
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/ValidationProblem" }
    QueueFull:
      description: CHUTEFLOW_MAX_QUEUED jobs are already waiting.
      headers:
        Retry-After:
          description: Seconds to wait before retrying.
          required: true
          schema: { type: integer, minimum: 0 }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Busy:
      description: |
        CHUTEFLOW_MAX_ENCODINGS fields are already held whole for downloads (PNG pictures,
        `.npz`, ESRI ASCII grids of other fields, deposits in-line in results), being encoded
        or sent (type `urn:chuteflow:problem:busy`). NPY, raw f32 and GeoTIFF stream and are
        not limited.
      headers:
        Retry-After:
          description: Seconds to wait before retrying.
          required: true
          schema: { type: integer, minimum: 0 }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }
    Unavailable:
      description: The database is unavailable.
      headers:
        Retry-After:
          required: true
          schema: { type: integer, minimum: 0 }
      content:
        application/problem+json:
          schema: { $ref: "#/components/schemas/Problem" }

  schemas:
    Link:
      type: object
      required: [href]
      properties:
        href: { type: string }
        rel: { type: string }
        type: { type: string }
        title: { type: string }
    Links:
      type: array
      items: { $ref: "#/components/schemas/Link" }
    Problem:
      type: object
      description: RFC 9457 problem details.
      required: [type, title, status, detail]
      properties:
        type: { type: string, description: "OGC exception URI, `urn:chuteflow:problem:*` or `about:blank`." }
        title: { type: string }
        status: { type: integer, minimum: 400, maximum: 599 }
        detail: { type: string }
    ValidationProblem:
      allOf:
        - $ref: "#/components/schemas/Problem"
        - type: object
          required: [errors]
          properties:
            errors:
              type: array
              minItems: 1
              items:
                type: object
                required: [pointer, reason]
                properties:
                  pointer: { type: string, description: "RFC 6901 JSON pointer into the request body." }
                  reason: { type: string }
    DashboardConfig:
      type: object
      required: [version, studies, token_required, limits, examples]
      properties:
        version: { type: string }
        studies: { type: boolean, description: Whether this server offers the studies API. }
        token_required: { type: boolean, description: Whether creating and dismissing need a bearer token. }
        reads_need_token: { type: boolean, description: "Whether reading jobs and studies needs a bearer token too (CHUTEFLOW_TOKENS_FILE)." }
        limits:
          type: object
          required: [max_cells, max_snapshots, max_body_bytes, max_queued]
          properties:
            max_cells: { type: integer, minimum: 0 }
            max_snapshots: { type: integer, minimum: 0 }
            max_body_bytes: { type: integer, minimum: 0 }
            max_queued: { type: integer, minimum: 0 }
        workers: { type: integer, minimum: 1 }
        solver_threads_per_job: { type: integer, minimum: 1 }
        examples:
          type: array
          items:
            type: object
            required: [id, title, scenario]
            properties:
              id: { type: string }
              title: { type: string }
              scenario: { type: object }
    LandingPage:
      type: object
      required: [title, links]
      properties:
        title: { type: string }
        description: { type: string }
        links: { $ref: "#/components/schemas/Links" }
    Conformance:
      type: object
      required: [conformsTo]
      properties:
        conformsTo:
          type: array
          items: { type: string }
    Health:
      type: object
      required: [status, version, backend, queued_jobs, running_jobs, workers, live_workers, solver_threads_per_job, cpu_level]
      properties:
        status:
          type: string
          enum: [ok, degraded]
          description: >-
            `degraded` when the server can read but not write (a full disk, a read-only file
            system): `reason` says why; new jobs and results cannot be stored until it is fixed.
        reason: { type: string }
        version: { type: string }
        backend:
          type: string
          enum: [sqlite, postgres]
          description: The store (CHUTEFLOW_DATABASE); its address and password are never shown.
        queued_jobs: { type: integer, minimum: 0 }
        running_jobs: { type: integer, minimum: 0 }
        workers: { type: integer, minimum: 0, description: "Jobs this process solves at once (0: an API-only process)." }
        live_workers:
          type: integer
          minimum: 0
          description: Worker processes (this one included when it solves) whose heartbeat is fresh (GET /workers).
        solver_threads_per_job: { type: integer, minimum: 1 }
        cpu_level:
          type: string
          enum: [generic, x86-64-v2, x86-64-v3, x86-64-v4]
          description: >-
            Instruction set the solver runs with: the highest this CPU supports, or the
            lower one forced by CHUTEFLOW_CPU_LEVEL. Results do not depend on it.
    WorkerList:
      type: object
      required: [workers, links]
      properties:
        workers:
          type: array
          items: { $ref: "#/components/schemas/Worker" }
        links: { $ref: "#/components/schemas/Links" }
    Worker:
      type: object
      required: [id, host, pid, version, cpu_level, role, slots, jobs, heartbeat_age_s, uptime_s]
      properties:
        id: { type: string, description: "host/pid/nonce, unique across restarts." }
        host: { type: string }
        pid: { type: integer, minimum: 0 }
        version: { type: string }
        cpu_level: { type: string, enum: [generic, x86-64-v2, x86-64-v3, x86-64-v4] }
        role: { type: string, enum: [serve, worker] }
        slots: { type: integer, minimum: 0, description: "Jobs it solves at once." }
        jobs: { type: integer, minimum: 0, description: "Jobs it held at its last heartbeat." }
        heartbeat_age_s: { type: number, description: "Seconds since its last heartbeat." }
        uptime_s: { type: number, description: "Seconds since it started." }
    ProcessSummary:
      type: object
      required: [id, version, jobControlOptions, links]
      properties:
        id: { type: string }
        title: { type: string }
        description: { type: string }
        version: { type: string }
        jobControlOptions:
          type: array
          items: { type: string, enum: [sync-execute, async-execute, dismiss] }
        outputTransmission:
          type: array
          items: { type: string, enum: [value, reference] }
        links: { $ref: "#/components/schemas/Links" }
    ProcessList:
      type: object
      required: [processes, links]
      properties:
        processes:
          type: array
          items: { $ref: "#/components/schemas/ProcessSummary" }
        links: { $ref: "#/components/schemas/Links" }
    ProcessDescription:
      allOf:
        - $ref: "#/components/schemas/ProcessSummary"
        - type: object
          required: [inputs, outputs]
          properties:
            inputs:
              type: object
              description: One entry per member of the Scenario schema.
              additionalProperties:
                type: object
                required: [schema]
                properties:
                  title: { type: string }
                  description: { type: string }
                  minOccurs: { type: integer }
                  maxOccurs: { type: integer }
                  schema: { type: object }
            outputs:
              type: object
              description: "`result` (JSON), `deposit` (the final thickness h: NPY, raw float32, PNG figure, ESRI ASCII grid, GeoTIFF or .npz) and `snapshots` (JSON)."
              additionalProperties:
                type: object
                required: [schema]
                properties:
                  title: { type: string }
                  schema: { type: object }
    JobStatus:
      type: string
      enum: [accepted, running, successful, failed, dismissed]
    FieldName:
      type: string
      enum: [h, u, v, static]
      default: h
    PeakFieldName:
      type: string
      enum: [h, speed, pressure, time_h, time_speed, time_pressure]
      default: h
    StatusInfo:
      type: object
      description: OGC statusInfo plus the solver's progress figures; `message`, `started` and `finished` are left out until they have a value.
      required: [jobID, processID, type, status, created, updated, progress, simulated_time_s, end_time_s, step, links]
      properties:
        jobID: { type: string, format: uuid }
        processID: { type: string, enum: [obstacle-flow] }
        type: { type: string, enum: [process] }
        status: { $ref: "#/components/schemas/JobStatus" }
        message: { type: string }
        created: { type: string, format: date-time }
        started: { type: string, format: date-time }
        finished: { type: string, format: date-time }
        updated: { type: string, format: date-time }
        progress: { type: integer, minimum: 0, maximum: 100 }
        simulated_time_s: { type: number, description: "Simulated time reached (s)." }
        end_time_s: { type: number, description: "Simulated end time (s)." }
        step: { type: integer, minimum: 0 }
        eta_s: { type: number, nullable: true, description: "Estimated wall-clock seconds to the end." }
        cell_steps_per_s: { type: number, nullable: true, description: "Solver throughput." }
        resumed_from_s: { type: number, nullable: true, description: "Simulated time of the checkpoint the job was last resumed from after a restart." }
        warnings:
          type: array
          description: "The job's warnings: its scenario's until it has a result, then the result's (docs/warnings.md). In the job's own status document and the execute response; not in job lists."
          items: { $ref: "#/components/schemas/Warning" }
        owner: { type: string, nullable: true, description: "The client that submitted the job (its name in CHUTEFLOW_TOKENS_FILE); null when no named client did." }
        worker:
          type: string
          nullable: true
          description: The worker (host/process id) of the latest attempt; null before one claimed the job.
        attempts:
          type: array
          description: The worker of every attempt, in order (a job is attempted again after a restart, a shutdown, or when its worker was lost).
          items: { type: string }
        study:
          type: object
          nullable: true
          description: The study this job is a member of, with its index there and its label.
          required: [studyID, index, label]
          properties:
            studyID: { type: string, format: uuid }
            index: { type: integer, minimum: 0 }
            label:
              type: string
              nullable: true
              maxLength: 200
              description: |
                The member's name after the study and its varied values
                (`width_slope #4: slope 35°, width 0.08 m`), or for a listed member after its own
                scenario name (`study #2: paper case`); at most 200 characters (a longer one ends
                in `…`). Every member's scenario keeps the base's name (the canonical scenario,
                name included, is what identical runs are recognised and reused by), so this is
                what tells the members apart in the job list. Null for members stored before
                labels were.
        links: { $ref: "#/components/schemas/Links" }
    StudyRequest:
      type: object
      description: |
        `{"name", "base": <scenario>, "vary": [{"pointer", "values"}], "combine"}` or
        `{"name", "members": [<scenario>, ...]}`, or the one-parameter search
        `{"name", "base": <scenario>, "search": {"pointer", "range", "target", "tolerance"}}`.
        Pointers (RFC 6901) address members of the base scenario with every default filled in
        (e.g. `/slope_deg`, `/obstacles/0/width_m`, or `/obstacles` with lists of obstacles as
        values).
      additionalProperties: false
      properties:
        name: { type: string, minLength: 1, maxLength: 200 }
        base: { $ref: "#/components/schemas/Scenario" }
        vary:
          type: array
          minItems: 1
          items:
            type: object
            additionalProperties: false
            required: [pointer, values]
            properties:
              pointer: { type: string, pattern: "^/" }
              values: { type: array, minItems: 1, items: {} }
        combine: { type: string, enum: [grid, zip], default: grid }
        members:
          type: array
          minItems: 1
          items: { $ref: "#/components/schemas/Scenario" }
        search:
          type: object
          description: |
            Finds the smallest value of the numeric member `pointer` in `range` whose member job
            meets `target` (the metric assumed monotone in the parameter), by bisection until
            the bracket is no wider than `tolerance`. Each evaluation is a member job; the first
            two are the ends of the range. A vacuum that does not close inside the domain counts
            as longer than the domain (it meets any `at_least` target on `vacuum_length_m`).
            For an obstacle member (`/obstacles/k/width_m`, ...) and a metric measured on the
            grid alone, a midpoint whose obstacle covers the same cells as an end of the
            bracket is not solved: it counts with that end's metric (`snapped`), and the search
            stops when the bracket is within one cell of the obstacle's geometry and says so.
            At most 2 + ⌈log₂((hi − lo) / tolerance)⌉
            evaluations, which must not exceed the server's member limit.
          additionalProperties: false
          required: [pointer, range, target, tolerance]
          properties:
            pointer: { type: string, pattern: "^/" }
            range:
              type: array
              minItems: 2
              maxItems: 2
              items: { type: number }
              description: "[lo, hi] with lo < hi; the scenarios at both ends must be valid."
            target: { $ref: "#/components/schemas/SearchTarget" }
            tolerance: { type: number, exclusiveMinimum: true, minimum: 0 }
    SearchTarget:
      type: object
      description: A metric column of the results table and exactly one of `at_least` and `at_most`.
      additionalProperties: false
      required: [metric]
      properties:
        metric: { type: string, example: vacuum_length_m }
        at_least: { type: number }
        at_most: { type: number }
    StudyStatus:
      type: string
      enum: [accepted, running, successful, failed, dismissed]
    StudyInfo:
      type: object
      required: [studyID, name, status, created, progress, counts, parameters, members, links]
      properties:
        studyID: { type: string, format: uuid }
        name: { type: string }
        status: { $ref: "#/components/schemas/StudyStatus" }
        created: { type: string, format: date-time }
        owner: { type: string, nullable: true, description: "The client that submitted the study (its members are that client's); null when no named client did." }
        progress: { type: integer, minimum: 0, maximum: 100 }
        eta_s: { type: number, nullable: true, description: "Estimated wall-clock seconds until every member has finished." }
        counts:
          type: object
          required: [accepted, running, successful, failed, dismissed]
          properties:
            accepted: { type: integer, minimum: 0 }
            running: { type: integer, minimum: 0 }
            successful: { type: integer, minimum: 0 }
            failed: { type: integer, minimum: 0 }
            dismissed: { type: integer, minimum: 0 }
        parameters: { type: array, items: { type: string } }
        members:
          type: array
          items:
            type: object
            required: [index, jobID, status, progress, values, reused]
            properties:
              index: { type: integer, minimum: 0 }
              jobID: { type: string, format: uuid }
              status: { $ref: "#/components/schemas/JobStatus" }
              progress: { type: integer, minimum: 0, maximum: 100 }
              values: { type: object, additionalProperties: true }
              reused: { type: boolean, description: "The member reused the results of an identical finished job." }
        search:
          type: object
          description: |
            For a search study: the search and its state. The study is `running` until the
            search is `done`, then `successful` (found or not) or `failed` (a member failed).
          required: [pointer, range, target, tolerance, done, found, answer, bracket, evaluations, message]
          properties:
            pointer: { type: string }
            range: { type: array, items: { type: number }, minItems: 2, maxItems: 2 }
            target: { $ref: "#/components/schemas/SearchTarget" }
            tolerance: { type: number }
            done: { type: boolean }
            found: { type: boolean }
            answer: { type: number, nullable: true, description: "The smallest value found to meet the target." }
            bracket:
              type: array
              minItems: 2
              maxItems: 2
              items: { type: number, nullable: true }
              description: |
                The largest value evaluated that does not meet the target and the smallest that
                does (null where there is none); the range before its ends are evaluated.
            evaluations: { type: integer, minimum: 0, description: "Members evaluated so far." }
            message: { type: string, nullable: true, description: "Why the search ended." }
            snapped:
              type: array
              description: "Values not solved, `[value, the member's value whose cells its obstacle covers]`; they count with that member's metric."
              items: { type: array, minItems: 2, maxItems: 2, items: { type: number } }
        warnings:
          type: array
          description: "For a search study: the warnings of its question (`search_tolerance_finer_than_cell`); each member's are in its result and the table's `warnings` column."
          items: { $ref: "#/components/schemas/Warning" }
        links: { $ref: "#/components/schemas/Links" }
    StudyList:
      type: object
      required: [studies, links]
      properties:
        studies:
          type: array
          items: { $ref: "#/components/schemas/StudyInfo" }
        links: { $ref: "#/components/schemas/Links" }
    StudyValidation:
      type: object
      required: [valid, warnings, name, parameters, members, values, cost]
      properties:
        valid: { type: boolean }
        warnings:
          type: array
          description: The question's warnings (a search's `search_tolerance_finer_than_cell`); each member's come with its result.
          items: { $ref: "#/components/schemas/Warning" }
        name: { type: string }
        parameters: { type: array, items: { type: string } }
        members: { type: integer, minimum: 1 }
        values: { type: array, items: { type: object, additionalProperties: true } }
        cost:
          type: object
          required: [estimated_seconds, solver_threads]
          properties:
            estimated_seconds: { type: number }
            solver_threads: { type: integer }
    StudyTable:
      type: object
      required: [studyID, status, columns, rows]
      properties:
        studyID: { type: string, format: uuid }
        status: { $ref: "#/components/schemas/StudyStatus" }
        columns: { type: array, items: { type: string } }
        rows:
          type: array
          items:
            type: array
            items:
              nullable: true
              oneOf:
                - { type: number }
                - { type: string }
                - { type: boolean }
    JobList:
      type: object
      required: [jobs, links]
      properties:
        jobs:
          type: array
          items: { $ref: "#/components/schemas/StatusInfo" }
        links: { $ref: "#/components/schemas/Links" }
    ExecuteRequest:
      type: object
      description: An OGC API – Processes 1.0 execute request.
      required: [inputs]
      additionalProperties: false
      properties:
        inputs: { $ref: "#/components/schemas/ExecuteInputs" }
        outputs: { $ref: "#/components/schemas/ExecuteOutputs" }
        response:
          type: string
          enum: [raw, document]
          default: raw
          description: How `GET /jobs/{jobId}/results` presents the outputs.
        subscriber: { $ref: "#/components/schemas/Subscriber" }
    ExecuteInputs:
      type: object
      additionalProperties: false
      description: |
        The members of the Scenario schema (every one optional: defaults are the paper's
        supercritical case), each given as it is or as an OGC qualified value
        `{"value": ..., "mediaType": "application/json"}`. Inputs by reference are refused.
      properties:
        name:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/name"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/name" } } }]
        slope_deg:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/slope_deg"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/slope_deg" } } }]
        material:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/material"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/material" } } }]
        inflow:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/inflow"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/inflow" } } }]
        domain:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/domain"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/domain" } } }]
        obstacles:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/obstacles"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/obstacles" } } }]
        schedule:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/schedule"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/schedule" } } }]
        initial:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/initial"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/initial" } } }]
        numerics:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/numerics"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/numerics" } } }]
        georeference:
          oneOf:
            - $ref: "#/components/schemas/Scenario/properties/georeference"
            - allOf: [{ $ref: "#/components/schemas/QualifiedValue" }, { properties: { value: { $ref: "#/components/schemas/Scenario/properties/georeference" } } }]
    QualifiedValue:
      type: object
      required: [value]
      additionalProperties: false
      properties:
        value: {}
        mediaType: { type: string, enum: [application/json] }
        encoding: { type: string }
        schema:
          oneOf:
            - { type: string }
            - { type: object }
    ExecuteOutputs:
      type: object
      description: The outputs wanted (leave it out for all), each in a media type it is offered in, by value (the default) or by reference.
      minProperties: 1
      additionalProperties: false
      properties:
        result: { $ref: "#/components/schemas/JsonOutputRequest" }
        deposit: { $ref: "#/components/schemas/FieldOutputRequest" }
        snapshots: { $ref: "#/components/schemas/JsonOutputRequest" }
    JsonOutputRequest:
      type: object
      additionalProperties: false
      properties:
        format:
          type: object
          additionalProperties: false
          properties:
            mediaType: { type: string, enum: [application/json] }
            encoding: { type: string }
            schema: { oneOf: [{ type: string }, { type: object }] }
        transmissionMode: { $ref: "#/components/schemas/TransmissionMode" }
    FieldOutputRequest:
      type: object
      additionalProperties: false
      properties:
        format:
          type: object
          additionalProperties: false
          properties:
            mediaType: { type: string, enum: [application/x-npy, application/octet-stream, image/png, text/plain, "image/tiff; application=geotiff", application/zip] }
            encoding: { type: string }
            schema: { oneOf: [{ type: string }, { type: object }] }
        transmissionMode: { $ref: "#/components/schemas/TransmissionMode" }
    TransmissionMode:
      type: string
      enum: [value, reference]
      default: value
    Subscriber:
      type: object
      description: |
        Callback URLs (`http://` or `https://`, to hosts on the server's
        CHUTEFLOW_CALLBACK_HOSTS; others are refused with 422; `https://` certificates are
        verified, a subscriber whose certificate does not verify is not called). Each status change of the job is POSTed there as its
        statusInfo: `inProgressUri` when it starts running (or is queued again after a
        restart), `successUri` when it succeeds, `failedUri` when it fails or is dismissed.
        A subscriber that is down changes nothing for the job.
      minProperties: 1
      additionalProperties: false
      properties:
        successUri: { type: string, format: uri }
        inProgressUri: { type: string, format: uri }
        failedUri: { type: string, format: uri }
    ResultsDocument:
      type: object
      description: The requested outputs (`response`:`document`), each a qualified value or a link.
      additionalProperties: false
      properties:
        result:
          oneOf:
            - type: object
              required: [mediaType, value]
              additionalProperties: false
              properties:
                mediaType: { type: string, enum: [application/json] }
                value: { $ref: "#/components/schemas/Result" }
            - $ref: "#/components/schemas/OutputLink"
        deposit:
          oneOf:
            - type: object
              required: [mediaType, encoding, value]
              additionalProperties: false
              properties:
                mediaType: { type: string, enum: [application/x-npy, application/octet-stream, image/png, text/plain, "image/tiff; application=geotiff", application/zip] }
                encoding: { type: string, enum: [base64] }
                value: { type: string, format: byte }
            - $ref: "#/components/schemas/OutputLink"
        snapshots:
          oneOf:
            - type: object
              required: [mediaType, value]
              additionalProperties: false
              properties:
                mediaType: { type: string, enum: [application/json] }
                value: { $ref: "#/components/schemas/SnapshotList" }
            - $ref: "#/components/schemas/OutputLink"
    OutputLink:
      type: object
      description: An output by reference.
      required: [href, type]
      additionalProperties: false
      properties:
        href: { type: string }
        type: { type: string }
        title: { type: string, description: The output id. }
    Georeference:
      type: object
      nullable: true
      default: null
      additionalProperties: false
      required: [epsg, origin]
      description: |
        Where the slope lies on a map (optional; null or absent: GeoTIFFs and ESRI ASCII grids
        stay in the local slope frame). A map shows the slope's horizontal projection: the
        slope point (x, y) lands at E = E0 + x cos ζ sin α − y cos α, N = N0 + x cos ζ cos α
        + y sin α, with (E0, N0) the origin, α the azimuth and ζ the scenario's slope_deg.
        The slope frame is right-handed with z the upward normal, so seen from above +y
        points to the left of the downslope direction. GeoTIFFs carry the CRS and the rotated
        transform; an ESRI ASCII grid cannot be rotated and is written in map coordinates
        only for an azimuth of 0, 90, 180 or 270 (otherwise its download answers 406).
      properties:
        epsg:
          type: integer
          minimum: 1024
          maximum: 32766
          description: EPSG code of a projected CRS in metres (e.g. 2056, CH1903+ / LV95; a UTM zone such as 32632). The common geographic ones (4326, 4258, 4269, 4150) are refused with 422.
        origin:
          type: array
          minItems: 2
          maxItems: 2
          items: { type: number }
          description: Map position [easting, northing] (m, in the CRS) of the slope frame's origin, x = 0 (the inflow edge) and y = 0 (the centre line).
        azimuth_deg:
          type: number
          minimum: 0
          maximum: 360
          exclusiveMaximum: true
          default: 0
          description: The downslope direction, degrees clockwise from grid north, in [0, 360).
    Scenario:
      type: object
      additionalProperties: false
      description: |
        A simulation scenario; every member is optional and defaults to the paper's
        supercritical case (35°, Fr 2.35, masonry sand, 2 m × 0.6 m at 1200 × 360 cells,
        3 × 8 cm block at x = 0.7 m, drainage at 45 s, end at 60 s). SI units in the names;
        x downslope from the inflow, y cross-slope with y = 0 on the centre line.
      properties:
        name:
          type: string
          minLength: 1
          maxLength: 200
          default: supercritical
          description: A label for the run.
        slope_deg:
          type: number
          exclusiveMinimum: true
          minimum: 0
          exclusiveMaximum: true
          maximum: 90
          default: 35.0
          description: Slope inclination ζ (degrees); must lie strictly between ζ1 and ζ2 of the material.
        material: { $ref: "#/components/schemas/Material" }
        inflow: { $ref: "#/components/schemas/Inflow" }
        domain: { $ref: "#/components/schemas/Domain" }
        obstacles:
          type: array
          description: Obstacles (solid, reflective). Each must cover at least one cell centre.
          items: { $ref: "#/components/schemas/Obstacle" }
          default:
            - { type: rectangle, front_x_m: 0.7, center_y_m: 0.0, length_m: 0.03, width_m: 0.08 }
        schedule: { $ref: "#/components/schemas/Schedule" }
        initial: { $ref: "#/components/schemas/Initial" }
        numerics: { $ref: "#/components/schemas/Numerics" }
        georeference: { $ref: "#/components/schemas/Georeference" }
    Material:
      description: A preset (Table 1 masonry sand, §2.1 glass beads) or a full custom parameter set.
      default: { preset: masonry_sand }
      oneOf:
        - $ref: "#/components/schemas/MaterialPreset"
        - $ref: "#/components/schemas/CustomMaterial"
    MaterialPreset:
      type: object
      additionalProperties: false
      required: [preset]
      properties:
        preset: { type: string, enum: [masonry_sand, glass_beads] }
    CustomMaterial:
      type: object
      additionalProperties: false
      required: [zeta1_deg, zeta2_deg, zeta3_deg, beta, beta_star, gamma, friction_length_m, kappa, grain_diameter_m]
      description: >-
        Friction-law parameters (2.5)–(2.11); ζ1 < ζ3 < ζ2 and ζ2 − ζ1 ≥ 0.5°. Each field is
        bounded to the range of real granular materials, with margin, so that the solver's
        coefficients stay finite; at the scenario's slope h_stop, h_start and ν must also come
        out finite and positive.
      properties:
        zeta1_deg: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 80, description: "ζ1 (degrees): thick/fast-flow friction angle; at most 80° (towards 90° tan ζ and h_stop diverge)." }
        zeta2_deg: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 80, description: "ζ2 (degrees): thin-flow friction angle, at least 0.5° above ζ1." }
        zeta3_deg: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 80, description: "ζ3 (degrees): static friction angle, strictly between ζ1 and ζ2." }
        beta: { type: number, minimum: 0.001, maximum: 10, description: "β of the flow rule (2.9); measured 0.14–1.07." }
        beta_star: { type: number, minimum: 0.001, maximum: 10, description: "β*: Froude number of the dynamic/intermediate transition; measured 0.06–0.19." }
        gamma: { type: number, minimum: 0, maximum: 10, description: "Γ: intercept of the flow rule (2.9); measured 0–2.01." }
        friction_length_m: { type: number, minimum: 0.000001, maximum: 0.01, description: "𝓛: frictional length scale (m), of the order of the grain size." }
        kappa: { type: number, minimum: 0.1, maximum: 10, description: "κ: exponent of the intermediate regime (2.7); 1 in the paper." }
        grain_diameter_m: { type: number, minimum: 0.000001, maximum: 0.01, description: "Grain diameter (m), powder to gravel; the grain-free threshold." }
        bulk_density_kg_m3: { type: number, minimum: 50, maximum: 5000, default: 1600, description: "Bulk density ρ (kg/m³), grains and pores, from fresh snow to dense rock debris: turns momentum fluxes into forces (N) and pressures (Pa); the dynamics do not depend on it. Presets: masonry sand 1600, glass beads 1500." }
    Inflow:
      description: Steady uniform inflow at x = 0, by its Froude number or its thickness.
      default: { froude: 2.35 }
      oneOf:
        - type: object
          additionalProperties: false
          required: [froude]
          properties:
            froude: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 10, description: "Inflow Froude number (thickness from the flow rule (2.9))." }
        - type: object
          additionalProperties: false
          required: [thickness_m]
          properties:
            thickness_m: { type: number, exclusiveMinimum: true, minimum: 0, description: "Inflow thickness h0 (m); its Froude number must be in (0, 10]." }
    Domain:
      type: object
      additionalProperties: false
      description: The plane [0, length_m] × [−width_m/2, width_m/2] and its grid.
      default: { length_m: 2.0, width_m: 0.6, cells_x: 1200, cells_y: 360 }
      properties:
        length_m: { type: number, exclusiveMinimum: true, minimum: 0, default: 2.0, description: "Length along x, downslope (m)." }
        width_m: { type: number, exclusiveMinimum: true, minimum: 0, default: 0.6, description: "Width along y (m)." }
        cells_x: { type: integer, minimum: 4, default: 1200, description: "Cells along x. cells_x × cells_y is limited by CHUTEFLOW_MAX_CELLS." }
        cells_y: { type: integer, minimum: 4, default: 360, description: "Cells along y." }
    Obstacle:
      description: An impermeable obstacle, tagged by `type`.
      oneOf:
        - $ref: "#/components/schemas/RectangleObstacle"
        - $ref: "#/components/schemas/CircleObstacle"
        - $ref: "#/components/schemas/PolygonObstacle"
      discriminator:
        propertyName: type
        mapping:
          rectangle: "#/components/schemas/RectangleObstacle"
          circle: "#/components/schemas/CircleObstacle"
          polygon: "#/components/schemas/PolygonObstacle"
    RectangleObstacle:
      type: object
      additionalProperties: false
      required: [type, front_x_m, center_y_m, length_m, width_m]
      description: Axis-aligned block inside the domain; front_x_m is its upstream face.
      properties:
        type: { type: string, enum: [rectangle] }
        front_x_m: { type: number }
        center_y_m: { type: number }
        length_m: { type: number, exclusiveMinimum: true, minimum: 0 }
        width_m: { type: number, exclusiveMinimum: true, minimum: 0 }
    CircleObstacle:
      type: object
      additionalProperties: false
      required: [type, center_x_m, center_y_m, radius_m]
      description: Circle whose centre lies inside the domain.
      properties:
        type: { type: string, enum: [circle] }
        center_x_m: { type: number }
        center_y_m: { type: number }
        radius_m: { type: number, exclusiveMinimum: true, minimum: 0 }
    PolygonObstacle:
      type: object
      additionalProperties: false
      required: [type, vertices_m]
      description: Simple (non-self-intersecting) polygon with vertices inside the domain, in order.
      properties:
        type: { type: string, enum: [polygon] }
        vertices_m:
          type: array
          minItems: 3
          maxItems: 10000
          items:
            type: array
            minItems: 2
            maxItems: 2
            items: { type: number }
    Schedule:
      type: object
      additionalProperties: false
      default: { end_time_s: 60.0, drain_start_s: 45.0, drain_duration_s: 0.5, snapshot_interval_s: 5.0, stop_when_static: false, peaks_from_s: null }
      properties:
        end_time_s: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 10000, default: 60.0, description: "Simulated end time (s)." }
        drain_start_s:
          type: number
          minimum: 0
          nullable: true
          default: 45.0
          description: Start of inflow drainage (s), before end_time_s; null keeps the inflow on.
        drain_duration_s: { type: number, exclusiveMinimum: true, minimum: 0, default: 0.5, description: "Drainage duration (s); exponential decay with e-folding time duration/5." }
        snapshot_interval_s:
          type: number
          exclusiveMinimum: true
          minimum: 0
          default: 5.0
          description: Interval between stored snapshots and time-series samples (s); end_time_s / snapshot_interval_s + 1 is limited by CHUTEFLOW_MAX_SNAPSHOTS.
        stop_when_static: { type: boolean, default: false, description: "After drainage, end the run once all material is static." }
        peaks_from_s:
          type: number
          minimum: 0
          nullable: true
          default: null
          description: >-
            From when the peak fields, peak forces and run-up count (s), before end_time_s. null:
            0 for a precursor start; for a uniform start once the initial layer has passed the
            last obstacle, 1.5 (length_m − the obstacles' largest x) / u0. The result's `peaks`
            group says which.
    PeaksWindow:
      type: object
      required: [from_s, rule]
      description: From when a run's peak fields, peak forces and run-up count, and why.
      properties:
        from_s: { type: number, minimum: 0, description: "Peaks count from this time (s) to the end." }
        rule: { type: string, description: "schedule.peaks_from_s, or the default for the start." }
    Warning:
      type: object
      required: [code, message, pointer, values]
      description: "A weak result (docs/warnings.md): a stable code, a message, the JSON pointer of the scenario member to change, and the numbers behind it (SI units in their names)."
      properties:
        code:
          type: string
          enum: [under_resolved_dead_zone, under_resolved_vacuum, thin_inflow, open_vacuum, high_gci, obstacle_finer_than_cell, search_tolerance_finer_than_cell, not_steady]
        message: { type: string }
        pointer: { type: string }
        values:
          type: object
          additionalProperties: { type: number, nullable: true }
    Initial:
      type: object
      additionalProperties: false
      required: [type]
      default: { type: precursor }
      description: >-
        `precursor` (the default, the paper's start): a thin static film, the flow arrives from
        the inflow. `uniform_flow`: the whole strip holds the uniform inflow at t = 0, the lee of
        the obstacles too, so the vacuum and the dead zone start filled with moving material and
        a thin static layer stays behind the block; steady sooner, and the peak fields count only
        from `schedule.peaks_from_s`.
      properties:
        type: { type: string, enum: [precursor, uniform_flow] }
    Numerics:
      type: object
      additionalProperties: false
      default: { cfl: 0.25, max_time_step_s: null, deposit_max_time_step_s: 0.0003, precursor_thickness_m: 0.0001, limiter_theta: 1.5, flux: central_upwind_contact, convergence_levels: 1, refinement: { mode: obstacles, margin_obstacle_widths: 0.5 } }
      properties:
        cfl: { type: number, exclusiveMinimum: true, minimum: 0, maximum: 0.5, default: 0.25, description: "CFL number." }
        max_time_step_s:
          type: number
          exclusiveMinimum: true
          minimum: 0
          nullable: true
          default: null
          description: Time-step cap (s); null (the default) = CFL-limited only. The paper's set-up is 0.0001.
        deposit_max_time_step_s:
          type: number
          exclusiveMinimum: true
          minimum: 0
          nullable: true
          default: 0.0003
          description: Time-step cap (s) from the start of drainage on, while the deposit forms (its thickness converges at first order in dt; 3e-4 s keeps it within 1 % of the dt -> 0 limit on the paper's case); null = none.
        precursor_thickness_m: { type: number, exclusiveMinimum: true, minimum: 0, default: 0.0001, description: "Precursor layer thickness (m), thinner than the inflow." }
        limiter_theta: { type: number, minimum: 1, maximum: 2, default: 1.5, description: "θ of the generalised minmod limiter." }
        flux:
          type: string
          enum: [kurganov_tadmor, central_upwind, central_upwind_contact]
          default: central_upwind_contact
          description: >-
            The face flux: central_upwind_contact (the default: central-upwind with the
            tangential momentum carried by the mass flux from its upwind side, so shear layers
            such as a dead zone's edge are not smeared; with the default refinement it reads the
            paper's cases within 5 % of their 0.83 mm values from a 3.33 mm base grid,
            docs/validation.md "The default numerics"); kurganov_tadmor (KT2000, the paper's:
            at the same cells its dead zone is about twice as far from the fine-grid value);
            central_upwind (Kurganov, Noelle & Petrova 2001: one-sided local speeds only). All
            keep static piles exactly at rest. Scenarios stored without a flux ran with
            kurganov_tadmor.
        refinement:
          default: { mode: obstacles, margin_obstacle_widths: 0.5 }
          description: >-
            Grid refinement. "obstacles" (the default; or {"mode": "obstacles",
            "margin_obstacle_widths": 0.5}): one level of static patches of base cells refined by 2 in x and y around
            each obstacle, from the theory's dead-zone length (7.23) upstream (at least the
            obstacle's width, also to each side) and vacuum length (8.8) downstream, plus
            margin_obstacle_widths obstacle widths (default 0.5, in [0, 10]), kept 3 base
            cells inside the domain and merged where two come within 3 cells. Each patch
            takes two steps of dt/2 per base step, with its ghost cells interpolated from the
            base grid and the base fluxes at its edges corrected to the fine ones, so volume
            is conserved to round-off and a static layer across an edge stays at rest. The
            steady, deposit and time-series diagnostics are read on the finest grid, and
            each obstacle's loads (force, peak force, run-up) on the patch that holds it with
            2 base cells to spare (else on the base grid). Field and peak-field downloads
            and pictures give the base grid (whose cells under a patch hold the average of
            their fine cells) or, with `grid=finest`, the uniform finest grid; the results and
            the snapshot list name each patch with its coordinates (`patches`). "none": the uniform grid of
            domain.cells_x × domain.cells_y (a stored scenario without this member ran on it).
          oneOf:
            - type: string
              enum: [none, obstacles]
            - type: object
              additionalProperties: false
              required: [mode]
              properties:
                mode: { type: string, enum: [none, obstacles] }
                margin_obstacle_widths: { type: number, minimum: 0, maximum: 10, default: 0.5 }
        convergence_levels:
          type: integer
          minimum: 1
          maximum: 3
          default: 1
          description: >-
            Grids for the grid-convergence estimate: 1 = this grid only; 2 or 3 also run the
            scenario on grids coarser by 2 (and 4), cells_x / 2^k × cells_y / 2^k, and report
            the `convergence` result group. cells_x and cells_y must then be multiples of 2
            (4) with at least 4 cells on the coarsest grid, and the obstacles must be seen
            on it. The coarse runs are added to the cost estimate and the job-time limit.
            The group covers the steady and deposit lengths and each obstacle's steady and
            peak force and run-up; a study's table then has the gci_* columns.
    InflowState:
      type: object
      required: [thickness_m, velocity_m_s, froude]
      properties:
        thickness_m: { type: number }
        velocity_m_s: { type: number }
        froude: { type: number }
    Theory:
      type: object
      description: The paper's predictions for the scenario (lengths in m).
      required: [h_stop_m, h_start_m, inflow_thickness_m, inflow_velocity_m_s, nu, stagnation_thickness_m, eta0]
      properties:
        h_stop_m: { type: number }
        h_start_m: { type: number }
        inflow_thickness_m: { type: number }
        inflow_velocity_m_s: { type: number }
        nu: { type: number }
        shock_thickness_m: { type: number, nullable: true }
        stagnation_thickness_m: { type: number }
        effective_width_m: { type: number, nullable: true }
        dead_zone_length_m: { type: number, nullable: true }
        eta0: { type: number }
        vacuum_length_m: { type: number, nullable: true }
        drained_deposit_thickness_m:
          type: number
          nullable: true
          description: "h0 / (1 + Fr0): the far-field deposit after a fast shut-off of the inflow (the deposition wave's head runs at u0 + sqrt(g h0 cos zeta)); not h_stop (docs/deposit.md)."
    CostEstimate:
      type: object
      description: >-
        The estimated wall time on this server: the scenario's own grid (cells, time step,
        steps) and, with numerics.convergence_levels > 1, its coarse grids.
      required: [cells, cell_updates_per_step, deposit_cell_updates_per_step, time_step_s, deposit_time_step_s, estimated_steps, solver_threads, throughput_cell_steps_per_s, setup_seconds, estimated_seconds, convergence_seconds, convergence_levels]
      properties:
        cells: { type: integer, description: "Base-grid cells." }
        cell_updates_per_step: { type: integer, description: "Cell updates of one step before drainage: the base cells and, with numerics.refinement, each patch's 2 × 2 fine cells per base cell in each of its sub-steps (two where CFL-limited, one where a time-step cap binds on both levels)." }
        deposit_cell_updates_per_step: { type: integer, description: "The same from the drainage start on, where the deposit cap may leave a patch one sub-step per base step." }
        time_step_s: { type: number, description: "The step before drainage (s)." }
        deposit_time_step_s: { type: number, description: "The step from the drainage start on (s), under deposit_max_time_step_s." }
        estimated_steps: { type: number, description: "Steps to end_time_s: the fed phase at time_step_s, the deposit phase at deposit_time_step_s." }
        solver_threads: { type: integer }
        throughput_cell_steps_per_s: { type: number, description: "The scenario's own grid's cell updates over its estimated solving time: the estimate's model of this machine's speed (time per cell update and per grid row, each further thread's share, a patch's serial interface work; docs/performance.md). Static tiles the run will skip count in full, so the estimate errs high." }
        setup_seconds: { type: number, description: "Rasterising the obstacles (s)." }
        estimated_seconds: { type: number, description: "Set-up and solving, the coarse convergence grids included (s)." }
        convergence_seconds: { type: number, description: "The coarse convergence grids' part of estimated_seconds (0 without them)." }
        convergence_levels:
          type: array
          description: The coarse grids, coarser by 2 then 4 (empty with convergence_levels 1).
          items: { $ref: "#/components/schemas/LevelCost" }
    LevelCost:
      type: object
      required: [cells_x, cells_y, time_step_s, deposit_time_step_s, estimated_steps, estimated_seconds, relative_cost, cell_updates_per_step, deposit_cell_updates_per_step]
      properties:
        cells_x: { type: integer }
        cells_y: { type: integer }
        cell_updates_per_step: { type: integer, description: "Cell updates of one step before drainage on this grid, its refinement patches' fine updates included." }
        deposit_cell_updates_per_step: { type: integer, description: "The same from the drainage start on." }
        time_step_s: { type: number, description: "The grid's own time step: a cap that binds on both grids keeps it equal to the fine grid's." }
        deposit_time_step_s: { type: number, description: "The grid's own step from the drainage start on." }
        estimated_steps: { type: number }
        estimated_seconds: { type: number }
        relative_cost: { type: number, description: "Cell updates over the fine grid's: 1/8 (1/64) on uniform grids when CFL-limited, 1/4 (1/16) under a binding cap." }
    ValidationReport:
      type: object
      required: [valid, warnings, peaks, scenario, inflow, theory, resolution, cost]
      properties:
        valid: { type: boolean, enum: [true] }
        warnings:
          type: array
          description: Where the result will be weak (docs/warnings.md); empty when nothing is.
          items: { $ref: "#/components/schemas/Warning" }
        peaks: { $ref: "#/components/schemas/PeaksWindow" }
        scenario: { $ref: "#/components/schemas/Scenario" }
        inflow: { $ref: "#/components/schemas/InflowState" }
        theory: { $ref: "#/components/schemas/Theory" }
        resolution: { $ref: "#/components/schemas/Resolution" }
        cost: { $ref: "#/components/schemas/CostEstimate" }
    Resolution:
      type: object
      description: >-
        How finely the grid resolves the lengths the theory predicts. At 3.33 mm cells the
        paper's supercritical dead zone spans 21 cells and comes out 12 % (central_upwind_contact)
        to 22 % (kurganov_tadmor) short of the 0.83 mm value (docs/validation.md, "The cell size
        at which the 5 % holds").
      required: [cell_length_m, cell_width_m, dead_zone_cells, vacuum_cells, dead_zone_cells_for_5_percent]
      properties:
        cell_length_m: { type: number, description: "Cell size along the slope, Δx (m)." }
        cell_width_m: { type: number, description: "Cell size across the slope, Δy (m)." }
        refined_cell_length_m: { type: number, description: "With numerics.refinement, the cell size along the slope on the patches round the obstacles (Δx/2), where the dead zone and vacuum are read; absent on a uniform grid." }
        dead_zone_cells: { type: number, nullable: true, description: "The dead-zone length (7.23) over the cell size it is read on (Δx, or refined_cell_length_m); null where the theory predicts none." }
        vacuum_cells: { type: number, nullable: true, description: "The vacuum length (8.8) over the cell size it is read on; null where the theory predicts none." }
        dead_zone_cells_for_5_percent:
          type: number
          nullable: true
          description: >-
            Cells along the dead-zone length (7.23) with which the paper's two cases kept the dead-zone
            length, vacuum length and stagnation thickness within 5 % of their 0.83 mm values, with the
            scenario's flux: 50 for central_upwind_contact; null for kurganov_tadmor and central_upwind,
            which were not there yet at 74 cells.
    FlowDiagnostics:
      type: object
      required: [max_thickness_m, static_volume_m3]
      properties:
        dead_zone_length_m: { type: number, nullable: true, description: "From the obstacle's front face to where the centre-line speed crosses 1 mm/s (m)." }
        exactly_static_dead_zone_length_m: { type: number, nullable: true, description: "The dead zone's exactly static part (zero momentum) from the face, to the cell (m); shorter by the band creeping slower than 1 mm/s at the tip." }
        vacuum_length_m: { type: number, nullable: true }
        stagnation_thickness_m: { type: number, nullable: true }
        corner_thickness_m: { type: number, nullable: true }
        bow_shock_standoff_m: { type: number, nullable: true }
        max_thickness_m: { type: number }
        static_volume_m3: { type: number }
    Result:
      type: object
      description: The `result` output; its `deposit` group holds the deposit's figures (the `deposit` output is its thickness field).
      required: [inflow, deposit, theory, mass_balance, run]
      properties:
        inflow: { $ref: "#/components/schemas/InflowState" }
        patches:
          description: Where the refinement patches of the deposit and peak fields lie (`grid=finest`); empty for a uniform run.
          allOf:
            - $ref: "#/components/schemas/FieldPatches"
        steady:
          description: Flow diagnostics at steady state (just before drainage, or at the end).
          nullable: true
          allOf:
            - $ref: "#/components/schemas/FlowDiagnostics"
        deposit:
          type: object
          required: [time_s, max_thickness_m, volume_m3]
          properties:
            time_s: { type: number }
            pile_length_m: { type: number, nullable: true }
            vacuum_length_m: { type: number, nullable: true }
            max_thickness_m: { type: number }
            far_field_thickness_m: { type: number, nullable: true }
            volume_m3: { type: number }
        theory: { $ref: "#/components/schemas/Theory" }
        resolution:
          description: Cells along the theory's lengths; absent in results stored before it.
          allOf:
            - $ref: "#/components/schemas/Resolution"
        loads:
          type: array
          description: One entry per obstacle, in scenario order.
          items: { $ref: "#/components/schemas/ObstacleLoad" }
        mass_balance:
          type: object
          required: [inflow_m3, outflow_m3, in_domain_m3, initial_m3, relative_error]
          properties:
            inflow_m3: { type: number }
            outflow_m3: { type: number }
            in_domain_m3: { type: number }
            initial_m3: { type: number }
            clamp_m3: { type: number }
            relative_error: { type: number }
        run:
          type: object
          required: [steps, cells, wall_time_s, cell_steps_per_s]
          properties:
            steps: { type: integer }
            cells: { type: integer }
            wall_time_s: { type: number }
            cell_steps_per_s: { type: number }
            cell_updates:
              type: integer
              description: Cell updates of the whole run on every grid level (a refinement patch's fine cells once per sub-step; two sub-steps of dt/2 per CFL-limited base step, one of dt where the patch's own CFL step allows it). Absent in results stored before it.
            simulated_time_s: { type: number }
            stopped_when_static: { type: boolean }
            skipped_cell_fraction:
              type: number
              description: Share of the cell-steps skipped because their tile was exactly at rest (the skipping changes no result).
            threads: { type: integer }
        convergence:
          $ref: "#/components/schemas/Convergence"
        peaks:
          description: From when the peak fields count; absent in results stored before it (from 0).
          allOf:
            - $ref: "#/components/schemas/PeaksWindow"
        warnings:
          type: array
          description: Where the numbers are weak (docs/warnings.md); empty when nothing is.
          items: { $ref: "#/components/schemas/Warning" }
        storage:
          type: object
          description: What storing snapshots and checkpoints cost the last attempt of the run.
          properties:
            snapshots_stored: { type: integer }
            snapshot_bytes_stored: { type: integer }
            checkpoints_stored: { type: integer }
            solver_wait_s: { type: number, description: "Wall time the solver thread spent handing data over (s)." }
            background_encode_s: { type: number }
            background_write_s: { type: number }
            attempt_wall_s: { type: number }
            solver_wait_fraction: { type: number }
        links:
          description: The job, its time series and snapshots, and every field of the deposit in every media type (`?field=&f=`).
          allOf:
            - $ref: "#/components/schemas/Links"
    Convergence:
      type: object
      description: >-
        The grid-convergence estimate (absent with numerics.convergence_levels 1): the
        scenario also solved on grids coarser by 2 (and 4), and for four results and each
        obstacle's steady and peak force and run-up their value on each grid, the observed
        order, the Richardson-extrapolated value and Roache's grid convergence index (GCI) of
        the fine value (Celik et al. 2008, J. Fluids Eng. 130).
      required: [refinement_ratio, levels, metrics]
      properties:
        refinement_ratio: { type: number, enum: [2], description: "Cell-size ratio of successive grids." }
        levels:
          type: array
          description: The grids, the scenario's own first.
          minItems: 2
          maxItems: 3
          items:
            type: object
            required: [cells_x, cells_y, dx_m, dy_m, steps, wall_time_s]
            properties:
              cells_x: { type: integer }
              cells_y: { type: integer }
              dx_m: { type: number }
              dy_m: { type: number }
              steps: { type: integer }
              wall_time_s: { type: number }
        metrics:
          type: object
          required: [dead_zone_length_m, vacuum_length_m, stagnation_thickness_m, far_field_thickness_m]
          properties:
            dead_zone_length_m: { $ref: "#/components/schemas/MetricConvergence" }
            vacuum_length_m: { $ref: "#/components/schemas/MetricConvergence" }
            stagnation_thickness_m: { $ref: "#/components/schemas/MetricConvergence" }
            far_field_thickness_m: { $ref: "#/components/schemas/MetricConvergence" }
        obstacles:
          type: array
          description: >-
            One entry per obstacle, scenario order: its loads and run-up with the same
            procedure. Absent in results stored before the loads had an uncertainty.
          items: { $ref: "#/components/schemas/ObstacleConvergence" }
    ObstacleConvergence:
      type: object
      description: >-
        One obstacle's loads and run-up on every grid (named as in its loads entry); a run-up
        the flow did not reach on some grid is status missing.
      required: [index, force_x_n, force_magnitude_n, peak_force_x_n, max_run_up_m]
      properties:
        index: { type: integer, description: "The obstacle's index in the scenario." }
        force_x_n:
          description: The steady downslope force (N).
          allOf: [{ $ref: "#/components/schemas/MetricConvergence" }]
        force_magnitude_n:
          description: The steady force's magnitude |(force_x_n, force_y_n)| (N).
          allOf: [{ $ref: "#/components/schemas/MetricConvergence" }]
        peak_force_x_n:
          description: The largest downslope force over the run (N).
          allOf: [{ $ref: "#/components/schemas/MetricConvergence" }]
        max_run_up_m:
          description: The largest thickness beside the obstacle's faces (m).
          allOf: [{ $ref: "#/components/schemas/MetricConvergence" }]
    MetricConvergence:
      type: object
      description: >-
        One result (named as in the steady and deposit groups) on every grid. With three grids
        p = ln((f3 − f2)/(f2 − f1))/ln 2, f_ext = f1 + (f1 − f2)/(2^p − 1) and
        GCI = 1.25 |(f1 − f2)/f1|/(2^p − 1); with two grids p = 2 (the formal order) and the
        safety factor is 3. The fine value's band is f1 ± GCI·|f1|.
      required: [values, observed_order, order, extrapolated, gci_fine, safety_factor, status, reason]
      properties:
        values:
          type: array
          description: The value on each grid, finest first; null where it is undefined.
          items: { type: number, nullable: true }
        observed_order: { type: number, nullable: true, description: "Observed on three grids with monotone convergence; null otherwise." }
        order: { type: number, nullable: true, description: "The order used: observed, or 2 with two grids." }
        extrapolated: { type: number, nullable: true, description: "Richardson-extrapolated value." }
        gci_fine: { type: number, nullable: true, description: "Grid convergence index of the fine value, relative (0.05 = 5 %)." }
        safety_factor: { type: number, description: "1.25 with three grids, 3 with two." }
        status:
          type: string
          enum: [monotone, assumed_order, oscillatory, divergent, converged, indeterminate, missing]
        reason: { type: string, nullable: true, description: "Why order, extrapolated or gci_fine are null, or what was assumed." }
    ObstacleLoad:
      type: object
      description: >-
        What one obstacle carries: the force of the flow on it (N; x downslope, y across), from
        the momentum flux the scheme exchanges through its faces (½ ρ g cos ζ h² plus the
        dynamic part of flow still moving into a face), and how thick the flow beside its faces
        has been.
      required: [index, force_x_n, force_y_n, peak_force_x_n, peak_force_y_n, peak_force_time_s]
      properties:
        index: { type: integer, description: "The obstacle's index in the scenario." }
        force_x_n: { type: number, description: "Steady force (N): just before drainage, or at the end without drainage." }
        force_y_n: { type: number }
        peak_force_x_n: { type: number, description: "Largest downslope force over the run (N), every step counted." }
        peak_force_y_n: { type: number, description: "Cross-slope force at the time of the peak (N)." }
        peak_force_time_s: { type: number }
        deposit_force_x_n: { type: number, nullable: true, description: "Force the final deposit leaves (N); null without drainage." }
        deposit_force_y_n: { type: number, nullable: true }
        max_run_up_m: { type: number, nullable: true, description: "Largest peak thickness in the cells beside its faces (m); null while the flow has not reached it." }
        max_run_up_at_m:
          type: array
          nullable: true
          description: Centre [x, y] of that cell (m).
          items: { type: number }
          minItems: 2
          maxItems: 2
    ObstacleForce:
      type: object
      required: [force_x_n, force_y_n]
      properties:
        force_x_n: { type: number }
        force_y_n: { type: number }
    Sample:
      allOf:
        - $ref: "#/components/schemas/FlowDiagnostics"
        - type: object
          required: [time_s, step, in_domain_m3, inflow_m3, outflow_m3]
          properties:
            time_s: { type: number }
            step: { type: integer }
            in_domain_m3: { type: number }
            inflow_m3: { type: number }
            outflow_m3: { type: number }
            forces:
              type: array
              description: The force on each obstacle (N), scenario order; in CSV the columns force_x_n_k, force_y_n_k.
              items: { $ref: "#/components/schemas/ObstacleForce" }
    TimeSeries:
      type: object
      required: [jobID, status, samples, links]
      properties:
        jobID: { type: string, format: uuid }
        status: { $ref: "#/components/schemas/JobStatus" }
        samples:
          type: array
          items: { $ref: "#/components/schemas/Sample" }
        links: { $ref: "#/components/schemas/Links" }
    FieldPatches:
      type: array
      description: "The refinement patches of a job's stored fields (the same for every snapshot, the deposit and the peak fields), in patch order; empty for a uniform run. Coordinates in the local frame of every download: x downslope from the inflow edge, y across from the centre line (m)."
      items:
        type: object
        required: [index, base_cells, ratio, x0_m, y0_m, x1_m, y1_m, cells, dx_m, dy_m]
        properties:
          index: { type: integer, minimum: 0 }
          base_cells:
            type: object
            description: "The base cells it refines: columns i0 ≤ i < i1 (along x), rows j0 ≤ j < j1 (along y), 0-based, row 0 at the smallest y."
            required: [i0, j0, i1, j1]
            properties:
              i0: { type: integer, minimum: 0 }
              j0: { type: integer, minimum: 0 }
              i1: { type: integer, minimum: 0 }
              j1: { type: integer, minimum: 0 }
          ratio: { type: integer, minimum: 2, description: Fine cells per base cell along x and along y. }
          x0_m: { type: number, description: "Outer edge of its first fine column (m): ratio × i0 × dx_m." }
          y0_m: { type: number, description: "Outer edge of its first fine row (m): −width/2 + ratio × j0 × dy_m." }
          x1_m: { type: number, description: Outer edge of its last fine column (m). }
          y1_m: { type: number, description: Outer edge of its last fine row (m). }
          cells:
            type: array
            description: "Its fine cells, [columns, rows] = [ratio × (i1 − i0), ratio × (j1 − j0)]."
            items: { type: integer, minimum: 1 }
            minItems: 2
            maxItems: 2
          dx_m: { type: number, description: "Fine cell size along x (m): the finest download's first X-Grid-Spacing value." }
          dy_m: { type: number, description: "Fine cell size along y (m)." }
    SnapshotList:
      type: object
      required: [jobID, snapshots, patches, links]
      properties:
        jobID: { type: string, format: uuid }
        patches: { $ref: "#/components/schemas/FieldPatches" }
        snapshots:
          type: array
          items:
            type: object
            required: [index, time_s, fields, links]
            properties:
              index: { type: integer, minimum: 0 }
              time_s: { type: number }
              fields:
                type: array
                items: { $ref: "#/components/schemas/FieldName" }
              links: { $ref: "#/components/schemas/Links" }
        links: { $ref: "#/components/schemas/Links" }
