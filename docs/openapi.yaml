openapi: 3.1.0
info:
  title: kenning
  version: "1"
  summary: Competence assessment for robots, with feedback from human experts.
  description: |
    The guide is docs/api.md. Every route except the public ones (`x-roles: [public]`) needs
    `Authorization: Bearer <token>`. `x-roles` lists the roles a route admits; an admin token
    passes every route. Missing or bad token: 401; a role that may not: 403; too many failed
    attempts from one address: 429. Errors are RFC 9457 problem documents
    (`application/problem+json`) whose `type` is one of the slugs under
    `components.schemas.Problem.properties.type`.
    The layout is kept simple on purpose (tests/server/openapi_contract_test.cc reads it):
    path keys at two spaces under `paths:`, method keys at four, `x-roles` at six.
servers:
  - url: /
security:
  - bearer: []
tags:
  - name: assess
  - name: prompts
  - name: knowledge
  - name: robots
  - name: audit
  - name: admin
  - name: service
paths:
  /v1/assess:
    post:
      tags: [assess]
      summary: Assess one frame (an embedding or an image).
      x-roles: [robot]
      parameters:
        - {name: robot, in: query, schema: {type: string}, description: raw image bodies only}
        - {name: skill, in: query, schema: {type: string}, description: raw image bodies only}
        - {name: session, in: query, schema: {type: string}, description: raw image bodies only}
        - {name: audit, in: query, schema: {type: string, enum: [queued, written], default: queued}, description: "written: answer once the audit row, and a joining frame's observation, are committed (a group commit); queued: at once, the row written within 200 ms, the observation with the store's next group of writes"}
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/FrameRequest"}
          multipart/form-data:
            schema:
              type: object
              required: [robot, image]
              properties:
                robot: {type: string}
                skill: {type: string}
                session: {type: string}
                image: {type: string, contentMediaType: image/jpeg}
          image/jpeg:
            schema: {type: string, contentMediaType: image/jpeg}
          image/png:
            schema: {type: string, contentMediaType: image/png}
      responses:
        "200":
          description: The assessment.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Assessment"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
        "429": {$ref: "#/components/responses/TooManyRequests"}
        "503": {$ref: "#/components/responses/Unavailable"}
  /v1/assess/batch:
    post:
      tags: [assess]
      summary: Assess the frames of one session in order.
      x-roles: [robot]
      parameters:
        - {name: audit, in: query, schema: {type: string, enum: [queued, written], default: queued}, description: "written: answer once the audit row, and a joining frame's observation, are committed (a group commit); queued: at once, the row written within 200 ms, the observation with the store's next group of writes"}
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [robot, frames]
              properties:
                robot: {type: string, maxLength: 128}
                skill: {type: string, maxLength: 128}
                session: {type: string, maxLength: 128}
                frames:
                  type: array
                  minItems: 1
                  maxItems: 256
                  items: {$ref: "#/components/schemas/FrameRequest"}
      responses:
        "200":
          description: One assessment per frame, in order.
          content:
            application/json:
              schema:
                type: object
                properties:
                  assessments:
                    type: array
                    items: {$ref: "#/components/schemas/Assessment"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "413": {$ref: "#/components/responses/TooLarge"}
        "415": {$ref: "#/components/responses/UnsupportedMediaType"}
  /v1/prompts:
    get:
      tags: [prompts]
      summary: Feedback prompts, newest first (a robot sees only its own).
      x-roles: [robot, expert, auditor]
      parameters:
        - {name: status, in: query, schema: {type: string, enum: [pending, answered]}}
        - {name: robot, in: query, schema: {type: string}}
        - {name: skill, in: query, schema: {type: string}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 100}}
      responses:
        "200":
          description: The prompts.
          content:
            application/json:
              schema:
                type: object
                properties:
                  prompts:
                    type: array
                    items: {$ref: "#/components/schemas/Prompt"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/prompts/{id}:
    get:
      tags: [prompts]
      summary: One prompt; `wait` long-polls until it is answered.
      x-roles: [robot, expert, auditor]
      parameters:
        - $ref: "#/components/parameters/Id"
        - {name: wait, in: query, schema: {type: integer, minimum: 0, maximum: 60, default: 0}}
      responses:
        "200":
          description: The prompt.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Prompt"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/prompts/{id}/frame:
    get:
      tags: [prompts]
      summary: The frame that raised the prompt.
      x-roles: [robot, expert, auditor]
      parameters:
        - $ref: "#/components/parameters/Id"
      responses:
        "200":
          description: The frame.
          content:
            image/jpeg:
              schema: {type: string, contentMediaType: image/jpeg}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/prompts/{id}/answer:
    post:
      tags: [prompts]
      summary: Answer a prompt; the memory learns at once.
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [competent]
              properties:
                competent: {type: boolean}
                comment: {type: string, maxLength: 4000}
      responses:
        "200":
          description: The answered prompt and how many memory entries learned from it.
          content:
            application/json:
              schema:
                type: object
                properties:
                  prompt: {$ref: "#/components/schemas/Prompt"}
                  propagated: {type: integer}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /v1/prompts/{id}/retract:
    post:
      tags: [prompts]
      summary: Take an answer back; its experiences leave the memory and the prompt is pending again.
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
      requestBody:
        required: false
        content:
          application/json:
            schema:
              type: object
              properties:
                reason: {type: string, maxLength: 4000}
      responses:
        "200":
          description: The prompt, pending again; how many experiences left the memory and how many propagated frames joined the prompt again.
          content:
            application/json:
              schema:
                type: object
                properties:
                  prompt: {$ref: "#/components/schemas/Prompt"}
                  retracted: {type: integer}
                  rejoined: {type: integer}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /v1/statements:
    get:
      tags: [knowledge]
      summary: Expert statements.
      x-roles: [expert, auditor]
      parameters:
        - {name: skill, in: query, schema: {type: string}}
      responses:
        "200":
          description: The statements.
          content:
            application/json:
              schema:
                type: object
                properties:
                  statements:
                    type: array
                    items: {$ref: "#/components/schemas/Statement"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
    post:
      tags: [knowledge]
      summary: Add a statement, as text or as fields.
      x-roles: [expert]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/StatementInput"}
      responses:
        "201":
          description: The new statement.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Statement"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "422": {$ref: "#/components/responses/Unparseable"}
  /v1/statements/{id}:
    get:
      tags: [knowledge]
      summary: One statement.
      x-roles: [expert, auditor]
      parameters:
        - $ref: "#/components/parameters/Id"
      responses:
        "200":
          description: The statement.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Statement"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
    put:
      tags: [knowledge]
      summary: Replace a statement; needs its version (field or If-Match).
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
        - $ref: "#/components/parameters/IfMatch"
      requestBody:
        required: true
        content:
          application/json:
            schema:
              allOf:
                - $ref: "#/components/schemas/StatementInput"
                - type: object
                  properties:
                    version: {type: integer}
      responses:
        "200":
          description: The updated statement.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Statement"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/StaleVersion"}
        "422": {$ref: "#/components/responses/Unparseable"}
        "428": {$ref: "#/components/responses/PreconditionRequired"}
    delete:
      tags: [knowledge]
      summary: Delete a statement; needs its version (query or If-Match).
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
        - $ref: "#/components/parameters/IfMatch"
        - {name: version, in: query, schema: {type: integer}}
      responses:
        "200":
          description: The deleted statement.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Statement"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/StaleVersion"}
        "428": {$ref: "#/components/responses/PreconditionRequired"}
  /v1/statements/parse:
    post:
      tags: [knowledge]
      summary: Parse a statement's text without saving it.
      x-roles: [expert]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [text]
              properties:
                text: {type: string}
      responses:
        "200":
          description: The parsed fields.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/ParsedStatement"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "422": {$ref: "#/components/responses/Unparseable"}
  /v1/statements/preview:
    post:
      tags: [knowledge]
      summary: What a statement would give, per reference environment, without saving it.
      x-roles: [expert]
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/StatementInput"}
      responses:
        "200":
          description: The statement as parsed and the environments ranked by `p`.
          content:
            application/json:
              schema:
                type: object
                properties:
                  statement: {$ref: "#/components/schemas/ParsedStatement"}
                  threshold: {type: number, description: the method's expert threshold}
                  action: {type: string, enum: [request_assistance, continue]}
                  acted_on:
                    type: integer
                    description: reference images (each against the others) the statement alone would send to `action`
                  images: {type: integer}
                  warnings: {type: array, items: {type: string}}
                  environments:
                    type: array
                    items:
                      type: object
                      properties:
                        environment: {type: string}
                        visual: {type: number}
                        semantic: {type: number}
                        p: {type: number}
                        path: {type: string}
                        images: {type: integer}
                        acted_on: {type: integer}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "422": {$ref: "#/components/responses/Unparseable"}
  /v1/concepts:
    get:
      tags: [knowledge]
      summary: The knowledge graph's concepts and relations.
      x-roles: [expert, auditor]
      responses:
        "200":
          description: Concepts and relations.
          content:
            application/json:
              schema:
                type: object
                properties:
                  concepts:
                    type: array
                    items: {$ref: "#/components/schemas/Concept"}
                  relations:
                    type: array
                    items: {$ref: "#/components/schemas/Relation"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
    post:
      tags: [knowledge]
      summary: Add a concept.
      x-roles: [expert]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [name]
              properties:
                name: {type: string}
                phrase: {type: string}
                aliases: {type: array, items: {type: string}}
                kind: {type: string}
      responses:
        "201":
          description: The new concept.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Concept"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "409": {$ref: "#/components/responses/Conflict"}
  /v1/concepts/{id}:
    delete:
      tags: [knowledge]
      summary: Delete a concept.
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
      responses:
        "200":
          description: The deleted concept.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Concept"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/Conflict"}
  /v1/concepts/{id}/relations:
    post:
      tags: [knowledge]
      summary: Relate a concept to another (is_a edges may not close a cycle).
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [type, to]
              properties:
                type: {type: string, enum: [is_a, related_to]}
                to:
                  oneOf:
                    - {type: integer}
                    - {type: string}
                weight: {type: number}
      responses:
        "201":
          description: The new relation.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Relation"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "422": {$ref: "#/components/responses/Cycle"}
  /v1/concepts/{id}/graph:
    get:
      tags: [knowledge]
      summary: The graph around a concept.
      x-roles: [expert, auditor]
      parameters:
        - $ref: "#/components/parameters/Id"
        - {name: depth, in: query, schema: {type: integer, minimum: 1, default: 2}}
      responses:
        "200":
          description: Nodes and edges.
          content:
            application/json:
              schema:
                type: object
                properties:
                  nodes:
                    type: array
                    items:
                      type: object
                      properties:
                        id: {type: integer}
                        name: {type: string}
                  edges:
                    type: array
                    items:
                      type: object
                      properties:
                        from: {type: integer}
                        to: {type: integer}
                        type: {type: string}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/relations/{id}:
    delete:
      tags: [knowledge]
      summary: Delete a relation.
      x-roles: [expert]
      parameters:
        - $ref: "#/components/parameters/Id"
      responses:
        "200":
          description: The deleted relation.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Relation"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/environments:
    get:
      tags: [knowledge]
      summary: The reference environments.
      x-roles: [expert, auditor]
      responses:
        "200":
          description: The reference set.
          content:
            application/json:
              schema:
                type: object
                properties:
                  environments:
                    type: array
                    items:
                      type: object
                      properties:
                        name: {type: string}
                        images: {type: integer}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/skills:
    get:
      tags: [knowledge]
      summary: The skills.
      x-roles: [expert, auditor]
      responses:
        "200":
          description: The skills.
          content:
            application/json:
              schema:
                type: object
                properties:
                  skills:
                    type: array
                    items: {$ref: "#/components/schemas/Skill"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
    post:
      tags: [knowledge]
      summary: Add a skill (idempotent; an existing name answers 200 with it).
      x-roles: [expert]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [name]
              properties:
                name: {type: string}
                description: {type: string}
      responses:
        "200":
          description: The existing skill.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Skill"}
        "201":
          description: The new skill.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Skill"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/skills/{name}:
    get:
      tags: [knowledge]
      summary: One skill with its settings and the values in force.
      x-roles: [expert, auditor]
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}}
      responses:
        "200":
          description: The skill.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Skill"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/skills/{name}/settings:
    patch:
      tags: [knowledge]
      summary: Change a skill's settings (the named ones; null gives the method's value back).
      x-roles: [admin]
      parameters:
        - {name: name, in: path, required: true, schema: {type: string}}
        - $ref: "#/components/parameters/IfMatch"
      requestBody:
        required: true
        content:
          application/json:
            schema:
              allOf:
                - $ref: "#/components/schemas/SkillSettings"
                - type: object
                  properties:
                    version: {type: integer, description: the settings version read}
      responses:
        "200":
          description: The skill as changed.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Skill"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
        "409": {$ref: "#/components/responses/StaleVersion"}
        "428": {$ref: "#/components/responses/PreconditionRequired"}
  /v1/robots:
    get:
      tags: [robots]
      summary: The robots that reported since the server started.
      x-roles: [expert, auditor]
      responses:
        "200":
          description: The robots.
          content:
            application/json:
              schema:
                type: object
                properties:
                  robots:
                    type: array
                    items: {$ref: "#/components/schemas/Robot"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/robots/{id}/timeline:
    get:
      tags: [robots]
      summary: A robot's assessments and answers, for plots.
      x-roles: [expert, auditor]
      parameters:
        - {name: id, in: path, required: true, schema: {type: string}, description: the robot}
        - {name: after, in: query, schema: {type: integer, minimum: 0, default: 0}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 5000, default: 1000}}
      responses:
        "200":
          description: The points after `after`.
          content:
            application/json:
              schema:
                type: object
                properties:
                  robot: {type: string}
                  points:
                    type: array
                    items: {$ref: "#/components/schemas/TimelinePoint"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/robots/{id}/frame:
    get:
      tags: [robots]
      summary: A robot's latest frame image.
      x-roles: [expert, auditor]
      parameters:
        - {name: id, in: path, required: true, schema: {type: string}, description: the robot}
      responses:
        "200":
          description: The frame.
          content:
            image/jpeg:
              schema: {type: string, contentMediaType: image/jpeg}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/map:
    get:
      tags: [robots]
      summary: References and recent frames projected on the references' first two principal axes.
      x-roles: [expert, auditor]
      responses:
        "200":
          description: The map.
          content:
            application/json:
              schema:
                type: object
                properties:
                  references:
                    type: array
                    items:
                      type: object
                      properties:
                        environment: {type: string}
                        x: {type: number}
                        y: {type: number}
                  frames:
                    type: array
                    items:
                      type: object
                      properties:
                        robot: {type: string}
                        verdict: {$ref: "#/components/schemas/Verdict"}
                        x: {type: number}
                        y: {type: number}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/events:
    get:
      tags: [robots]
      summary: Server-Sent Events (prompt.raised, prompt.answered, statement.changed, knowledge.changed, assessment).
      x-roles: [expert, auditor]
      parameters:
        - {name: robot, in: query, schema: {type: string}}
        - {name: Last-Event-ID, in: header, schema: {type: string}}
      responses:
        "200":
          description: The event stream; a comment line every 15 s keeps it open.
          content:
            text/event-stream:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/audit:
    get:
      tags: [audit]
      summary: The audit trail; json is paged, ndjson and csv stream every matching row.
      x-roles: [auditor]
      parameters:
        - {name: since, in: query, schema: {type: string}, description: "UTC, inclusive (2026-01-31 or 2026-01-31T12:00:00Z)"}
        - {name: until, in: query, schema: {type: string}, description: UTC, exclusive}
        - {name: actor, in: query, schema: {type: string}}
        - {name: action, in: query, schema: {type: string}, description: "exact, or a prefix ending in '.' (statement.)"}
        - {name: entity, in: query, schema: {type: string}}
        - {name: entity_id, in: query, schema: {type: string}}
        - {name: after_seq, in: query, schema: {type: integer, minimum: 0, default: 0}}
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 1000, default: 100}, description: json only}
        - {name: format, in: query, schema: {type: string, enum: [json, ndjson, csv], default: json}}
      responses:
        "200":
          description: The rows in seq order.
          content:
            application/json:
              schema:
                type: object
                properties:
                  rows:
                    type: array
                    items: {$ref: "#/components/schemas/AuditRow"}
                  next_after_seq:
                    type: [integer, "null"]
                    description: pass as after_seq for the next page; null on the last page
            application/x-ndjson:
              schema: {type: string, description: one AuditRow per line}
            text/csv:
              schema: {type: string, description: RFC 4180 with a header line}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/audit/verify:
    get:
      tags: [audit]
      summary: Walk the hash chain.
      x-roles: [auditor]
      responses:
        "200":
          description: The verification.
          content:
            application/json:
              schema:
                type: object
                required: [ok, rows, first_bad, message]
                properties:
                  ok: {type: boolean}
                  rows: {type: integer}
                  first_bad: {type: [integer, "null"]}
                  message: {type: string}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/tokens:
    get:
      tags: [admin]
      summary: The tokens (never their text or hash).
      x-roles: [admin]
      responses:
        "200":
          description: The tokens.
          content:
            application/json:
              schema:
                type: object
                properties:
                  tokens:
                    type: array
                    items: {$ref: "#/components/schemas/Token"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
    post:
      tags: [admin]
      summary: Create a token; the answer is the only time its text is shown.
      x-roles: [admin]
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              required: [name, role]
              properties:
                name: {type: string, minLength: 1, maxLength: 128}
                role: {$ref: "#/components/schemas/Role"}
                expires_at: {type: string, description: a future UTC time; absent or empty means never}
      responses:
        "201":
          description: The new token, with its text.
          content:
            application/json:
              schema:
                allOf:
                  - $ref: "#/components/schemas/Token"
                  - type: object
                    required: [token]
                    properties:
                      token: {type: string, pattern: "^kn_"}
        "400": {$ref: "#/components/responses/BadRequest"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /v1/tokens/{id}:
    delete:
      tags: [admin]
      summary: Revoke a token; it fails at once.
      x-roles: [admin]
      parameters:
        - $ref: "#/components/parameters/Id"
      responses:
        "200":
          description: The revoked token.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Token"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
        "404": {$ref: "#/components/responses/NotFound"}
  /v1/whoami:
    get:
      tags: [service]
      summary: The caller's token name and role.
      x-roles: [robot, expert, auditor, admin]
      responses:
        "200":
          description: The caller.
          content:
            application/json:
              schema:
                type: object
                properties:
                  name: {type: string}
                  role: {$ref: "#/components/schemas/Role"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
  /v1/info:
    get:
      tags: [service]
      summary: Versions, vectors, embedder, reference set, calibration report and counts.
      x-roles: [robot, expert, auditor, admin]
      responses:
        "200":
          description: The service information.
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Info"}
        "401": {$ref: "#/components/responses/Unauthenticated"}
  /v1/openapi.yaml:
    get:
      tags: [service]
      summary: This document.
      x-roles: [public]
      security: []
      responses:
        "200":
          description: OpenAPI 3.1.
          content:
            application/yaml:
              schema: {type: string}
        "404": {$ref: "#/components/responses/NotFound"}
  /healthz:
    get:
      tags: [service]
      summary: Liveness.
      x-roles: [public]
      security: []
      responses:
        "200":
          description: Alive.
          content:
            application/json:
              schema:
                type: object
                properties:
                  status: {type: string, const: ok}
  /readyz:
    get:
      tags: [service]
      summary: Readiness (the model is loaded and the server is not stopping).
      x-roles: [public]
      security: []
      responses:
        "200":
          description: Ready.
          content:
            application/json:
              schema:
                type: object
                properties:
                  status: {type: string, const: ready}
        "503": {$ref: "#/components/responses/Unavailable"}
  /metrics:
    get:
      tags: [service]
      summary: Prometheus metrics (requests by route and status, latencies, prompts open, memory).
      x-roles: [auditor]
      responses:
        "200":
          description: Prometheus text exposition format 0.0.4.
          content:
            text/plain:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthenticated"}
        "403": {$ref: "#/components/responses/Forbidden"}
  /:
    get:
      tags: [service]
      summary: The expert page (web/index.html).
      x-roles: [public]
      security: []
      responses:
        "200":
          description: The page.
          content:
            text/html:
              schema: {type: string}
        "404": {$ref: "#/components/responses/NotFound"}
  /{file}:
    get:
      tags: [service]
      summary: One of the page's files (web/).
      x-roles: [public]
      security: []
      parameters:
        - {name: file, in: path, required: true, schema: {type: string}}
      responses:
        "200":
          description: The file (html, js, css, svg, png, ico, json).
        "404": {$ref: "#/components/responses/NotFound"}
  /vendor/{file}:
    get:
      tags: [service]
      summary: One of the page's vendored libraries (web/vendor/).
      x-roles: [public]
      security: []
      parameters:
        - {name: file, in: path, required: true, schema: {type: string}}
      responses:
        "200":
          description: The file.
        "404": {$ref: "#/components/responses/NotFound"}
components:
  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: "kn_... tokens from `kenning token create` or POST /v1/tokens"
  parameters:
    Id:
      name: id
      in: path
      required: true
      schema: {type: integer, minimum: 1}
    IfMatch:
      name: If-Match
      in: header
      schema: {type: string}
      description: the version, quoted ("3")
  responses:
    BadRequest:
      description: invalid-input (with `field`) or malformed-json.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unauthenticated:
      description: unauthenticated; missing, malformed, unknown, expired or revoked token.
      headers:
        WWW-Authenticate:
          schema: {type: string}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Forbidden:
      description: forbidden; the token's role may not use this route.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    NotFound:
      description: not-found.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Conflict:
      description: conflict (for example a prompt answered twice).
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    StaleVersion:
      description: stale-version; `current` holds the stored object.
      content:
        application/problem+json:
          schema:
            allOf:
              - $ref: "#/components/schemas/Problem"
              - type: object
                properties:
                  current: {$ref: "#/components/schemas/Statement"}
    PreconditionRequired:
      description: precondition-required; PUT/DELETE without a version.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    TooLarge:
      description: too-large (body, image, embedding or batch over its limit).
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    UnsupportedMediaType:
      description: unsupported-media-type.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unparseable:
      description: unparseable-statement; `accepted_forms` lists what the parser understands.
      content:
        application/problem+json:
          schema:
            allOf:
              - $ref: "#/components/schemas/Problem"
              - type: object
                properties:
                  accepted_forms: {type: array, items: {type: string}}
    Cycle:
      description: cycle; an is_a edge that would close a cycle.
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    TooManyRequests:
      description: too-many-requests; too many failed authentication attempts from this address.
      headers:
        Retry-After:
          schema: {type: integer}
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
    Unavailable:
      description: unavailable (for example image input on a server without an embedder).
      content:
        application/problem+json:
          schema: {$ref: "#/components/schemas/Problem"}
  schemas:
    Problem:
      type: object
      description: RFC 9457. Every error answer, including 405 (with an `Allow` header) and 500.
      required: [type, title, status, detail]
      properties:
        type:
          type: string
          enum:
            - /problems/invalid-input
            - /problems/malformed-json
            - /problems/unauthenticated
            - /problems/forbidden
            - /problems/not-found
            - /problems/method-not-allowed
            - /problems/conflict
            - /problems/failed-precondition
            - /problems/stale-version
            - /problems/precondition-required
            - /problems/too-large
            - /problems/unsupported-media-type
            - /problems/unparseable-statement
            - /problems/unprocessable
            - /problems/cycle
            - /problems/too-many-requests
            - /problems/unavailable
            - /problems/internal
            - /problems/bad-request
        title: {type: string}
        status: {type: integer}
        detail: {type: string, description: what went wrong and what to do}
        field: {type: string, description: the offending input field or query parameter}
    Role:
      type: string
      enum: [robot, expert, auditor, admin]
    Verdict:
      type: string
      enum: [competent, incompetent, unknown]
    Action:
      type: string
      enum: [continue, ask_human, request_assistance]
    FrameRequest:
      type: object
      description: exactly one of `embedding` and `image`; robot/skill/session may come from the batch.
      properties:
        robot: {type: string, maxLength: 128}
        skill:
          type: string
          maxLength: 128
          description: an existing skill (404 otherwise), case-insensitive; absent - the default skill
        session: {type: string, maxLength: 128}
        embedding:
          type: array
          minItems: 1
          items: {type: number}
          description: the embedder's dimension; finite numbers
        image: {type: string, contentEncoding: base64, description: JPEG or PNG}
        context: {type: object, description: at most 4096 bytes of JSON; stored with the prompt}
    Evidence:
      type: object
      properties:
        statement_id: {type: integer}
        statement: {type: string}
        competent: {type: boolean}
        environment: {type: string}
        visual: {type: number}
        semantic: {type: number}
        p: {type: number, description: always visual × semantic}
        path: {type: string}
        rule: {type: string, enum: [max, sum]}
        terms:
          type: array
          description: rule sum, each environment's part (visual × semantic of the terms sum to p)
          items:
            type: object
            properties:
              environment: {type: string}
              visual: {type: number}
              semantic: {type: number}
    Versions:
      type: object
      properties:
        method: {type: string}
        vectors: {type: string}
        embedder: {type: string}
        references: {type: string}
        calibration: {type: string}
        knowledge: {type: string}
        settings: {type: string, description: "the skill's settings in force, e.g. v2 known_threshold=0.5 ... fallback=request_assistance"}
    Assessment:
      type: object
      required: [id, robot, known, competence, expert, action, method, versions]
      properties:
        id: {type: string}
        robot: {type: string}
        skill: {type: string}
        session: {type: string}
        time: {type: string, format: date-time}
        audit: {type: string, enum: [queued, written], description: "what became of the audit row when the answer was sent (see ?audit)"}
        known:
          type: object
          properties:
            p: {type: number, minimum: 0, maximum: 1}
            threshold: {type: number}
            nearest:
              oneOf:
                - type: "null"
                - type: object
                  properties:
                    id: {type: integer}
                    distance: {type: number}
                    label: {type: string, enum: [competent, incompetent]}
        competence:
          type: object
          properties:
            p: {type: number, minimum: -1, maximum: 1}
            verdict: {$ref: "#/components/schemas/Verdict"}
            source: {type: string, enum: [memory, expert, none, timeout]}
            held: {type: boolean, description: a stop kept from the session's previous frame (docs/methods.md)}
        expert:
          type: object
          properties:
            p_incompetent: {type: number}
            p_competent: {type: number}
            applies: {type: boolean}
            explanation:
              oneOf:
                - type: "null"
                - $ref: "#/components/schemas/Evidence"
            alternatives:
              type: array
              items: {$ref: "#/components/schemas/Evidence"}
        action: {$ref: "#/components/schemas/Action"}
        prompt:
          type: object
          description: present when the frame raised or joined a prompt (ask_human, or the fallback of a timed-out one)
          properties:
            id: {type: integer}
            status: {type: string}
            created: {type: boolean, description: false when the frame joined an open prompt}
            timed_out: {type: boolean, description: the prompt waited past its skill's timeout; the action is the fallback}
        method: {type: string}
        versions: {$ref: "#/components/schemas/Versions"}
    Prompt:
      type: object
      required: [id, status, robot]
      properties:
        id: {type: integer}
        status: {type: string, enum: [pending, answered]}
        robot: {type: string}
        skill: {type: string}
        session: {type: string}
        created_at: {type: string}
        p_known: {type: number}
        frame_url: {type: [string, "null"]}
        assessment:
          oneOf:
            - type: "null"
            - $ref: "#/components/schemas/Assessment"
        answer:
          oneOf:
            - type: "null"
            - type: object
              properties:
                competent: {type: boolean}
                comment: {type: string}
                by: {type: string}
                at: {type: string}
        deadline:
          type: [string, "null"]
          description: when a pending prompt stops waiting (its skill's prompt_timeout_s); null never
        timed_out: {type: boolean, description: pending past its deadline; its robot is told the fallback}
        fallback: {type: [string, "null"], enum: [request_assistance, continue, null]}
    StatementInput:
      type: object
      description: "`text` (parsed), or `polarity` and `concept`"
      properties:
        text: {type: string}
        polarity: {type: string, enum: [competent, not_competent]}
        concept: {type: string}
        skill: {type: string}
        weight: {type: number}
        note: {type: string}
    ParsedStatement:
      type: object
      properties:
        polarity: {type: string, enum: [competent, not_competent]}
        concept: {type: string}
        skill: {type: string}
    Statement:
      type: object
      required: [id, version, text, polarity, concept, skill]
      properties:
        id: {type: integer}
        version: {type: integer}
        text: {type: string}
        polarity: {type: string, enum: [competent, not_competent]}
        concept: {type: string}
        skill: {type: string}
        weight: {type: number}
        note: {type: string}
        author: {type: string}
        updated_by: {type: string}
        created_at: {type: string}
        updated_at: {type: string}
    Concept:
      type: object
      required: [id, name]
      properties:
        id: {type: integer}
        name: {type: string}
        phrase: {type: string}
        aliases: {type: array, items: {type: string}}
        kind: {type: string}
    Relation:
      type: object
      required: [id, from, to, type]
      properties:
        id: {type: integer}
        from: {type: integer}
        to: {type: integer}
        type: {type: string, enum: [is_a, related_to]}
        weight: {type: number}
    Skill:
      type: object
      properties:
        id: {type: integer}
        name: {type: string}
        description: {type: string}
        created_by: {type: string}
        created_at: {type: string}
        settings: {$ref: "#/components/schemas/SkillSettings"}
        version: {type: integer, description: the settings version}
        effective:
          type: object
          description: every value in force (the method's where the skill sets none)
          properties:
            known_threshold: {type: number}
            expert_threshold: {type: number}
            continue_weight: {type: number}
            prompt_timeout_s: {type: integer}
            fallback: {type: string, enum: [request_assistance, continue]}
            summary: {type: string, description: as answers name it in versions.settings}
    SkillSettings:
      type: object
      description: a skill's own settings; null keeps the method's value or the default
      properties:
        known_threshold: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1}
        expert_threshold: {type: [number, "null"], exclusiveMinimum: 0, exclusiveMaximum: 1}
        continue_weight: {type: [number, "null"], minimum: 1, maximum: 1000}
        prompt_timeout_s:
          type: [integer, "null"]
          minimum: 0
          maximum: 604800
          description: seconds a prompt waits before its robot is told the fallback; 0 never (default 300)
        fallback:
          type: [string, "null"]
          enum: [request_assistance, continue, null]
          description: what a robot is told once its prompt timed out (default request_assistance)
    TimelinePoint:
      type: object
      properties:
        seq: {type: integer}
        time: {type: string}
        kind: {type: string, enum: [assessment, answer]}
        assessment_id: {type: string}
        skill: {type: string}
        session: {type: string}
        p_known: {type: number}
        competence: {type: number}
        verdict: {$ref: "#/components/schemas/Verdict"}
        action: {$ref: "#/components/schemas/Action"}
        source: {type: string}
        prompt_id: {type: [integer, "null"]}
        asked: {type: boolean, description: this frame raised a prompt}
        answer: {type: [boolean, "null"], description: the answer on kind answer}
    Robot:
      type: object
      properties:
        robot: {type: string}
        assessments: {type: integer}
        last_seen: {type: string}
        last:
          oneOf:
            - type: "null"
            - $ref: "#/components/schemas/TimelinePoint"
        frame_url: {type: [string, "null"]}
    AuditRow:
      type: object
      required: [seq, time, actor, role, action, entity, entity_id, outcome, details, hash]
      properties:
        seq: {type: integer, description: "1, 2, 3, ... without gaps"}
        time: {type: string}
        actor: {type: string}
        role: {type: string}
        action: {type: string, description: "assess, prompt.answer, statement.update, token.create, auth.fail, ..."}
        entity: {type: string}
        entity_id: {type: string}
        outcome: {type: string}
        details: {type: object}
        prev_hash: {type: string}
        hash: {type: string}
    Token:
      type: object
      required: [id, name, role]
      properties:
        id: {type: integer}
        name: {type: string}
        role: {$ref: "#/components/schemas/Role"}
        created_by: {type: string}
        created_at: {type: string}
        expires_at: {type: [string, "null"]}
        revoked_at: {type: [string, "null"]}
    Info:
      type: object
      properties:
        version: {type: string}
        method: {type: string}
        versions: {$ref: "#/components/schemas/Versions"}
        embedder: {type: string}
        vectors: {type: string}
        references:
          type: object
          properties:
            name: {type: string}
            environments: {type: array, items: {type: string}}
            images: {type: integer}
        calibration:
          type: object
          properties:
            s_star: {type: number}
            scale: {type: number}
            kernel_width: {type: number}
            report: {type: string}
            histogram:
              type: object
              properties:
                edges: {type: array, items: {type: number}}
                counts: {type: array, items: {type: integer}}
        counts:
          type: object
          properties:
            memory: {type: integer}
            statements: {type: [integer, "null"]}
            prompts_open: {type: [integer, "null"]}
            robots: {type: integer}
        started_at: {type: string}
