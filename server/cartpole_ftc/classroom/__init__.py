"""The classroom load: a class played against a server before the lesson, to see that it
holds (``cartpole-ftc classroom``, or ``python -m cartpole_ftc.classroom``).

``load`` plays the class and reports; ``members`` are its tabs, REST users and health
probe, ``attacks`` its bad student; ``tab`` is the browserless tab client, ``server`` a
server in a process of its own, ``usage`` what the server and the machine use (/proc).
"""
