-- wrk script: POSTs prepared bodies in turn, so every request carries a
-- different frame (JPEGs of scene15, or batches of them).
-- Environment: KENNING_TOKEN (a robot token), KENNING_BODIES (a file listing
-- one body file per line, or "token<TAB>file" where each body is its own
-- robot's), KENNING_PATH (e.g. /v1/assess?robot=wrk-robot),
-- KENNING_CONTENT_TYPE (image/jpeg, application/json, ...), KENNING_EXPECT_STATUS
-- (the answers' status, 200 unless given: the first three others are printed).
local default_token = os.getenv("KENNING_TOKEN")
local path = os.getenv("KENNING_PATH")
local content_type = os.getenv("KENNING_CONTENT_TYPE")
local expected_status = tonumber(os.getenv("KENNING_EXPECT_STATUS") or "200")
local bodies = {}
local tokens = {}
for line in io.lines(os.getenv("KENNING_BODIES")) do
  local token, name = line:match("^([^\t]+)\t(.+)$")
  if not name then token, name = default_token, line end
  local f = assert(io.open(name, "rb"))
  table.insert(bodies, f:read("*a"))
  table.insert(tokens, token)
  f:close()
end

local threads = {}
function setup(thread)
  thread:set("first", #threads)
  table.insert(threads, thread)
end

local next_body = nil
function request()
  -- Each wrk thread starts at its own offset, so threads send different frames.
  next_body = ((next_body or first * 7919) % #bodies) + 1
  return wrk.format("POST", path, {
    ["Authorization"] = "Bearer " .. tokens[next_body],
    ["Content-Type"] = content_type,
  }, bodies[next_body])
end

local errors = 0
asked = 0
function response(status, headers, body)
  if body:find('"action":"ask_human"', 1, true) then asked = asked + 1 end
  if status ~= expected_status then
    errors = errors + 1
    if errors <= 3 then io.stderr:write("status " .. status .. ": " .. body .. "\n") end
  end
end

function done(summary, latency, requests)
  local answers_asking = 0
  for _, thread in ipairs(threads) do answers_asking = answers_asking + thread:get("asked") end
  io.write(string.format(
    "wrk: %d requests, %.1f req/s, p50 %.2f ms, p99 %.2f ms, max %.2f ms, non-2xx %d, socket errors %d\n",
    summary.requests, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000,
    summary.errors.status,
    summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout))
  io.write(string.format("wrk answers: %d asked a human (ask_human)\n", answers_asking))
end
