"""A node's status on /diagnostics: published on change (and logged once), key-values
formatted when they are published."""


from diagnostic_msgs.msg import DiagnosticArray

from fixture_nodes.ros import Diagnostics, ERROR, OK, WARN

from conftest import spin_until


def test_changes_are_published_and_logged_once_with_refreshed_values(ros_node, monkeypatch):
    from fixture_nodes.ros import diagnostics as module
    node, executor = ros_node
    logged = []
    real = module._rcutils_log
    assert real is not None                 # rclpy's own rcutils call is there

    def log(severity, name, message, *where):
        logged.append((severity, name, message))
        real(severity, name, message, *where)   # and it takes these arguments
    monkeypatch.setattr(module, '_rcutils_log', log)
    got = []
    node.create_subscription(DiagnosticArray, '/diagnostics', lambda m: got.extend(m.status),
                             10)
    diagnostics = Diagnostics(node, 'test task')
    latest = {'count': 0}
    diagnostics.refresh = lambda: {'latest': latest['count']}
    assert spin_until(executor, lambda: diagnostics.pub.get_subscription_count() >= 1)
    for k in range(5):                  # the same status five times: one publication
        latest['count'] = k
        diagnostics.set(WARN, 'predicted acceleration differs')
    diagnostics.set(ERROR, 'UNSTABLE: lift-off at L1')
    diagnostics.set(OK, 'stable again', log=False)
    assert spin_until(executor, lambda: len(got) >= 3)
    warn, error, ok = got[:3]
    assert (warn.level, warn.message) == (WARN, 'predicted acceleration differs')
    assert {v.key: v.value for v in warn.values} == {'latest': '0'}    # at its publication
    assert {v.key: v.value for v in error.values} == {'latest': '4'}
    assert (error.level, ok.level, ok.message) == (ERROR, OK, 'stable again')
    assert error.name == 'test_node: test task'
    # Each change logged once, at its severity, on the node's logger (log=False: not).
    assert logged == [(module.LoggingSeverity.WARN, 'test_node', 'predicted acceleration '
                       'differs'), (module.LoggingSeverity.ERROR, 'test_node',
                                    'UNSTABLE: lift-off at L1')]
