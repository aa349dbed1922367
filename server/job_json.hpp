#pragma once
// The JSON faces of a job: the POST /api/jobs request (parsed strictly: unknown fields and
// wrong types are errors naming the field), the job document the API returns, the event
// payloads of the SSE stream and the record the store keeps. nlohmann_json stays in
// job_json.cpp.
#include <stdexcept>
#include <string>
#include <vector>

#include "server/job.hpp"
#include "server/request_error.hpp"

namespace emvlio::server {

// Parses the body of POST /api/jobs into an unresolved spec (input paths as given). Throws
// RequestError(400, field, ...) for malformed JSON, unknown fields and wrong types.
JobSpec parse_job_request(const std::string& body);

// The job as GET /api/jobs/{id} returns it (links are relative to /api/jobs/{id}).
std::string job_to_json(const JobInfo& info);
// {"jobs": [...]} newest first, as given.
// A page of the list: {"jobs": [...], "next": "<id to pass as ?before=>" or null}.
std::string jobs_page_to_json(const std::vector<JobInfo>& jobs, bool more);
std::string error_to_json(int status, const std::string& field, const std::string& message);

// SSE payloads.
std::string progress_event_json(const JobInfo& info);
std::string state_event_json(const JobInfo& info);
std::string snapshot_event_json(const std::string& job_id, std::uint64_t version);

// The store's record of a job (round-trips every JobInfo field).
std::string job_record_to_json(const JobInfo& info);
JobInfo job_record_from_json(const std::string& text);

// The parts of a snapshot that snapshot.bin leaves out (stage timings, camera lights, the
// VIO's status), as JSON for a job worker's messages (worker_protocol.hpp). The reader throws
// a std::exception on text that is not such an object.
std::string snapshot_extras_to_json(const odometry::OdometrySnapshot& snapshot);
void snapshot_extras_from_json(const std::string& text, odometry::OdometrySnapshot& snapshot);

// {"name":..., "version":..., "git":..., "api":...}
std::string version_json(const std::string& version, const std::string& build);

// Ground-truth-free evaluation stats (stats.json) from the final progress of a job.
std::string stats_to_json(const JobInfo& info, double wall_time_s);

}  // namespace emvlio::server
