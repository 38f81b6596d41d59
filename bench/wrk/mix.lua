-- wrk script: the expert side of a mixed load, on one connection. Cycles
-- through: a novel frame from a second robot (often raises a prompt), the oldest
-- pending prompt of that robot, its answer, and an edit of one statement
-- (If-Match with the version the last answer carried), so prompts are raised
-- and answered and the knowledge changes while robots assess.
-- Environment: KENNING_MIX_ROBOT_TOKEN (a robot token named "mix-robot"),
-- KENNING_EXPERT_TOKEN, KENNING_STATEMENT_ID and KENNING_STATEMENT_VERSION
-- (an existing statement), KENNING_DIM, KENNING_MIX_DELAY_MS (pause between
-- requests; default 25).
local robot_token = os.getenv("KENNING_MIX_ROBOT_TOKEN")
local expert_token = os.getenv("KENNING_EXPERT_TOKEN")
local statement_id = os.getenv("KENNING_STATEMENT_ID")
local version = tonumber(os.getenv("KENNING_STATEMENT_VERSION") or "1")
local dim = tonumber(os.getenv("KENNING_DIM") or "1280")
local pause = tonumber(os.getenv("KENNING_MIX_DELAY_MS") or "25")
local texts = { "not competent in nature", "not competent in kitchen" }

local threads = {}
function setup(thread) table.insert(threads, thread) end

local step, pending = 0, nil
local kind = nil
counts = { assess = 0, prompts = 0, answers = 0, edits = 0, failed = 0 }

local function json_headers(token)
  return { ["Authorization"] = "Bearer " .. token, ["Content-Type"] = "application/json" }
end

-- Ten random coordinates of an otherwise zero vector: about half of these
-- frames are far enough from everything remembered to raise a prompt.
local function frame()
  local values = {}
  for i = 1, dim do values[i] = "0" end
  for _ = 1, 10 do values[math.random(dim)] = string.format("%.3f", 5 * math.random()) end
  return '{"robot":"mix-robot","session":"mix","embedding":[' .. table.concat(values, ",") .. ']}'
end

function init(args) math.randomseed(11) end

function delay() return pause end

function request()
  step = step % 4 + 1
  if step == 1 then
    kind = "assess"
    return wrk.format("POST", "/v1/assess", json_headers(robot_token), frame())
  elseif step == 2 then
    kind = "prompts"
    return wrk.format("GET", "/v1/prompts?status=pending&robot=mix-robot&limit=1",
                      { ["Authorization"] = "Bearer " .. expert_token })
  elseif step == 3 and pending then
    kind = "answers"
    local body = string.format('{"competent": %s, "comment": "mix"}',
                               math.random() < 0.5 and "true" or "false")
    local path = "/v1/prompts/" .. pending .. "/answer"
    pending = nil
    return wrk.format("POST", path, json_headers(expert_token), body)
  end
  step = 4
  kind = "edits"
  local headers = json_headers(expert_token)
  headers["If-Match"] = '"' .. version .. '"'
  local body = '{"text": "' .. texts[version % 2 + 1] .. '"}'
  return wrk.format("PUT", "/v1/statements/" .. statement_id, headers, body)
end

function response(status, headers, body)
  if status < 200 or status > 299 then
    counts.failed = counts.failed + 1
    io.stderr:write(string.format("mix: %s answered %d: %s\n", kind, status, body:sub(1, 200)))
  else
    counts[kind] = counts[kind] + 1
  end
  if kind == "prompts" then
    pending = body:match('"/v1/prompts/(%d+)/frame"')
  elseif kind == "edits" then  -- 200: the statement; 409: its current version
    version = tonumber(body:match('"version":(%d+)')) or version
  end
end

function done(summary, latency, requests)
  local total = { assess = 0, prompts = 0, answers = 0, edits = 0, failed = 0 }
  for _, t in ipairs(threads) do
    local c = t:get("counts")
    for k, v in pairs(c) do total[k] = total[k] + v end
  end
  io.write(string.format(
    "mix: %d requests, %.0f req/s, p50 %.2f ms, p99 %.2f ms, max %.2f ms, non-2xx %d, socket errors %d; " ..
    "novel frames %d, prompt reads %d, answers %d, statement edits %d\n",
    summary.requests, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000,
    summary.errors.status, summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout,
    total.assess, total.prompts, total.answers, total.edits))
end
