#include "commands.hpp"

#include "robopack/core/error.hpp"
#include "robopack/io/order_json.hpp"
#include "robopack/serve/server.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <ostream>
#include <pthread.h>
#include <string>
#include <thread>

namespace robopack::cli {

namespace {

/// "HOST:PORT", "[::1]:PORT" or "PORT" into the options.
void parse_bind(const std::string& text, serve::ServerOptions& o) {
  std::string host = o.host, port = text;
  if (const std::size_t colon = text.rfind(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    port = text.substr(colon + 1);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  }
  std::size_t used = 0;
  int p = -1;
  try {
    p = std::stoi(port, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (host.empty() || used == 0 || used != port.size() || p < 0 || p > 65535)
    throw Error("--bind: '" + text + "' is not HOST:PORT (e.g. 127.0.0.1:8080; port 0: any free one)");
  o.host = host;
  o.port = p;
}

std::string read_token(const std::string& file) {
  std::string t = io::read_text_file(file);
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r' || t.back() == ' ')) t.pop_back();
  if (t.empty()) throw Error(file + ": the token file is empty");
  if (t.find_first_of(" \t\r\n") != std::string::npos) throw Error(file + ": the token must be one line without spaces");
  return t;
}

}  // namespace

// robopack serve [--bind 127.0.0.1:8080] [--data DIR] [--workers N] [--token-file F]: the packing
// service (docs/serve.md). Runs until SIGTERM or SIGINT, then stops gracefully.
void add_serve_command(CLI::App& app, Io& io) {
  struct Args {
    std::string bind = "127.0.0.1:8080", data = "robopack-data", token_file;
    serve::ServerOptions server;
  };
  auto args = std::make_shared<Args>();
  serve::ServerOptions& s = args->server;
  auto* cmd = app.add_subcommand("serve", "The packing service over HTTP (plans, evaluations, whole jobs kept in SQLite)");
  cmd->add_option("--bind", args->bind, "Address and port to listen on (port 0: any free one, printed)")
      ->capture_default_str();
  cmd->add_option("--data", args->data, "Folder of the job database (jobs.db) and the jobs' result files")
      ->capture_default_str();
  cmd->add_option("--workers", s.workers, "Job workers (default: cores - 1, at least 1)")->check(CLI::Range(0, 256));
  cmd->add_option("--token-file", args->token_file,
                  "File holding the bearer token every route but /healthz requires (required off loopback)");
  cmd->add_option("--max-body", s.max_body_bytes, "Largest request body [bytes]")->capture_default_str()
      ->check(CLI::Range(1024, 1 << 30));
  cmd->add_option("--max-items", s.limits.max_items, "Most items per order")->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--max-plan-time", s.limits.max_plan_time_s, "Largest planning budget a request may ask [s]")
      ->capture_default_str()->check(CLI::Range(0.001, 3600.0));
  cmd->add_option("--max-queued", s.max_queued_jobs, "Queued jobs beyond which POST /v1/jobs gets 503")
      ->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--plan-slots", s.plan_slots, "Synchronous plans computed at once (default: cores)")
      ->check(CLI::Range(0, 256));
  cmd->add_option("--job-time-limit", s.job_time_limit_s, "A job running longer fails [s]")->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  cmd->add_option("--http-threads", s.http_threads, "Connections served at once")->capture_default_str()
      ->check(CLI::Range(2, 4096));
  cmd->add_option("--grace", s.grace_s, "On SIGTERM, how long running jobs may finish before they are cancelled [s]")
      ->capture_default_str()->check(CLI::Range(0.0, 3600.0));
  cmd->callback([args, &io] {
    serve::ServerOptions o = args->server;
    parse_bind(args->bind, o);
    o.data = args->data;
    if (!args->token_file.empty()) o.token = read_token(args->token_file);
    // Every thread the server starts inherits this mask; this one takes the signals with sigwait().
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGTERM);
    sigaddset(&signals, SIGINT);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    serve::Server server(o);
    server.start();
    io.out << "robopack serve: listening on http://" << (o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host)
           << ":" << server.port() << " (data " << o.data.string() << ")" << std::endl;
    int sig = 0;
    sigwait(&signals, &sig);
    io.err << "robopack serve: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ": stopping (running jobs get "
           << o.grace_s << " s)" << std::endl;
    // A job that does not see its cancellation in time is left running in the store: the next
    // start queues it again.
    std::thread watchdog([grace = o.grace_s] {
      std::this_thread::sleep_for(std::chrono::duration<double>(grace + 30));
      std::fputs("robopack serve: a job did not stop in time; exiting (it runs again at the next start)\n", stderr);
      std::_Exit(0);
    });
    watchdog.detach();
    server.stop();
    io.err << "robopack serve: stopped" << std::endl;
    if (sig == SIGINT) throw Interrupted{};  // exit code 130; SIGTERM: 0
  });
}

}  // namespace robopack::cli
