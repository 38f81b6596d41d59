-- wrk script: POST /v1/assess with a fixed 1280-d embedding (one robot).
-- Environment: KENNING_TOKEN (a robot token named "wrk-robot"), KENNING_DIM,
-- KENNING_REQUESTS (optional: each wrk thread stops after this many answers),
-- KENNING_AUDIT (queued, the default, or written: see docs/security.md).
local token = os.getenv("KENNING_TOKEN")
local dim = tonumber(os.getenv("KENNING_DIM") or "1280")
math.randomseed(7)
local values = {}
for i = 1, dim do values[i] = string.format("%.4f", math.random()) end
wrk.method = "POST"
wrk.path = "/v1/assess?audit=" .. (os.getenv("KENNING_AUDIT") or "queued")
wrk.headers["Content-Type"] = "application/json"
wrk.headers["Authorization"] = "Bearer " .. token
wrk.body = '{"robot":"wrk-robot","session":"bench","embedding":[' .. table.concat(values, ",") .. ']}'

local limit = tonumber(os.getenv("KENNING_REQUESTS") or "0")
local answered = 0
local errors = 0
function response(status, headers, body)
  if status ~= 200 then errors = errors + 1 end
  answered = answered + 1
  if limit > 0 and answered >= limit then wrk.thread:stop() end
end

function done(summary, latency, requests)
  io.write(string.format("wrk: %d requests, %.0f req/s, p50 %.2f ms, p99 %.2f ms, max %.2f ms, non-2xx %d, socket errors %d\n",
    summary.requests, summary.requests / (summary.duration / 1e6),
    latency:percentile(50) / 1000, latency:percentile(99) / 1000, latency.max / 1000,
    summary.errors.status, summary.errors.connect + summary.errors.read + summary.errors.write + summary.errors.timeout))
  io.write(string.format("wrk errors: connect %d, read %d, write %d, timeout %d\n",
    summary.errors.connect, summary.errors.read, summary.errors.write, summary.errors.timeout))
end
